#include "platform/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

namespace rsms::dds {

namespace {

// OpenSSL objects owned by unique_ptr, so every error path frees them.
struct Free {
  void operator()(BIO* p) const { BIO_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
template <typename T>
using Owned = std::unique_ptr<T, Free>;

// The reason OpenSSL gave last (and clears its error queue).
std::string openssl_reason() {
  std::string reason;
  while (const unsigned long e = ERR_get_error()) {
    char text[256];
    ERR_error_string_n(e, text, sizeof text);
    reason = text;  // the last one is the most specific
  }
  return reason.empty() ? "no reason given" : reason;
}

Owned<BIO> open_file(const std::string& what, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw SecurityError(what + " file not found: " + path);
  Owned<BIO> bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) throw SecurityError(what + " file cannot be read: " + path);
  return bio;
}

Owned<X509> read_certificate(const std::string& what, const std::string& path) {
  auto bio = open_file(what, path);
  Owned<X509> cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) throw SecurityError(what + " " + path + " is not a PEM X.509 certificate (" + openssl_reason() + ")");
  return cert;
}

std::string text_of(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

std::string time_text(const ASN1_TIME* t) {
  Owned<BIO> bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), t);
  return text_of(bio.get());
}

std::string subject_rfc2253(X509* cert) {
  Owned<BIO> bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  return text_of(bio.get());
}

// The certificate is within its validity at `now`.
void check_dates(const std::string& what, const std::string& path, X509* cert, std::time_t now) {
  std::time_t t = now;
  if (X509_cmp_time(X509_get0_notBefore(cert), &t) > 0) {
    throw SecurityError(what + " " + path + " is not valid before " + time_text(X509_get0_notBefore(cert)));
  }
  if (X509_cmp_time(X509_get0_notAfter(cert), &t) < 0) {
    throw SecurityError(what + " " + path + " expired on " + time_text(X509_get0_notAfter(cert)));
  }
}

Owned<X509_STORE> store_of(X509* ca, std::time_t now) {
  Owned<X509_STORE> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  return store;
}

// The content of an S/MIME document signed by the CA of `store` (what Fast DDS verifies, in text mode).
std::string verified_content(const std::string& what, const std::string& path, X509_STORE* store,
                             const std::string& ca_path) {
  auto bio = open_file(what, path);
  BIO* raw_content = nullptr;
  Owned<PKCS7> p7(SMIME_read_PKCS7(bio.get(), &raw_content));
  Owned<BIO> content(raw_content);
  if (!p7) throw SecurityError(what + " " + path + " is not an S/MIME signed document (" + openssl_reason() + ")");
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, content.get(), out.get(), PKCS7_TEXT) != 1) {
    throw SecurityError(what + " " + path + " is not signed by the permissions CA " + ca_path + " (" +
                        openssl_reason() + ")");
  }
  return text_of(out.get());
}

// "CN=a, O=b,C=c" -> {"C=c", "CN=a", "O=b"}: attribute order and blanks around them do not matter.
std::vector<std::string> name_attributes(const std::string& name) {
  std::vector<std::string> out = split_list(name);
  for (auto& a : out) {
    const auto eq = a.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string s) {
      const auto b = s.find_first_not_of(' ');
      const auto e = s.find_last_not_of(' ');
      return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
    };
    a = trim(a.substr(0, eq)) + "=" + trim(a.substr(eq + 1));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The text between <tag> and </tag> from `from` on, or empty; `end` (if given) gets the position after it.
std::string element(const std::string& xml, const std::string& tag, std::size_t from = 0, std::size_t* end = nullptr) {
  const auto b = xml.find("<" + tag + ">", from);
  if (b == std::string::npos) return {};
  const auto start = b + tag.size() + 2;
  const auto e = xml.find("</" + tag + ">", start);
  if (e == std::string::npos) return {};
  if (end != nullptr) *end = e + tag.size() + 3;
  return xml.substr(start, e - start);
}

// "2026-12-16T16:41:01" (UTC) -> time_t; -1 when malformed.
std::time_t xml_time(const std::string& text) {
  std::tm tm{};
  if (std::sscanf(text.c_str(), "%d-%d-%dT%d:%d:%d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min,
                  &tm.tm_sec) != 6) {
    return -1;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return timegm(&tm);
}

// A grant of `permissions` names the certificate's subject and is valid at `now` (as Fast DDS takes the first
// grant that does both). Subjects are compared as sets of type=value attributes; escaped commas are not supported.
void check_grant(const SecurityFiles& files, const std::string& permissions, const std::string& subject,
                 std::time_t now) {
  const auto wanted = name_attributes(subject);
  std::vector<std::string> others;
  // The validity of the last grant for this subject that did not apply (messages are built after the loop).
  std::string not_before, not_after;
  bool out_of_time = false;
  std::size_t at = 0;
  for (;;) {
    std::size_t end = 0;
    const std::string grant = element(permissions, "subject_name", at, &end);
    if (end == 0) break;
    at = end;
    if (name_attributes(grant) != wanted) {
      others.push_back("'" + grant + "'");
      continue;
    }
    const std::string validity = element(permissions, "validity", at);
    not_before = element(validity, "not_before");
    not_after = element(validity, "not_after");
    const std::time_t b = xml_time(not_before);
    const std::time_t e = xml_time(not_after);
    if (b >= 0 && e >= 0 && now >= b && now <= e) return;
    out_of_time = true;
  }
  if (out_of_time) {
    const bool readable = xml_time(not_before) >= 0 && xml_time(not_after) >= 0;
    throw SecurityError(
        "permissions " + files.permissions + ": the grant for '" + subject + "' " +
        (readable ? "is valid from " + not_before + " to " + not_after + " UTC, not now"
                  : "has no readable validity (not_before '" + not_before + "', not_after '" + not_after + "')"));
  }
  std::string named;
  for (const auto& o : others) named += (named.empty() ? "" : ", ") + o;
  throw SecurityError("permissions " + files.permissions + " do not match the certificate " + files.certificate +
                      ": its subject '" + subject + "' has no grant (the grants are for " +
                      (named.empty() ? std::string("nobody") : named) + ")");
}

}  // namespace

SecurityFiles security_files(const std::string& dir, const std::string& role) {
  if (role.empty() ||
      !std::all_of(role.begin(), role.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; })) {
    throw SecurityError("DDS security role '" + role + "' is not a role name ([a-z_]+)");
  }
  const std::filesystem::path d = std::filesystem::absolute(dir);
  auto in = [&](const std::string& name) { return (d / name).string(); };
  return {in("identity_ca.cert.pem"),    in(role + ".cert.pem"), in(role + ".key.pem"),
          in("permissions_ca.cert.pem"), in("governance.p7s"),   in(role + ".permissions.p7s")};
}

void validate_security_files(const SecurityFiles& files, std::time_t now) {
  // Missing files first, all of them at once: the likeliest mistake is a wrong directory or role.
  std::string missing;
  for (const auto* path : {&files.identity_ca, &files.certificate, &files.private_key, &files.permissions_ca,
                           &files.governance, &files.permissions}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(*path, ec)) missing += (missing.empty() ? "" : ", ") + *path;
  }
  if (!missing.empty()) throw SecurityError("DDS security file not found: " + missing);

  const auto identity_ca = read_certificate("identity CA certificate", files.identity_ca);
  check_dates("identity CA certificate", files.identity_ca, identity_ca.get(), now);
  const auto cert = read_certificate("certificate", files.certificate);
  check_dates("certificate", files.certificate, cert.get(), now);
  {
    const auto store = store_of(identity_ca.get(), now);
    Owned<X509_STORE_CTX> ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1) {
      throw SecurityError("certificate " + files.certificate + " is not issued by the identity CA " +
                          files.identity_ca + " (" +
                          X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
    }
  }
  {
    auto bio = open_file("private key", files.private_key);
    Owned<EVP_PKEY> key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key) {
      throw SecurityError("private key " + files.private_key + " is not an unencrypted PEM private key (" +
                          openssl_reason() + ")");
    }
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      throw SecurityError("private key " + files.private_key + " does not belong to the certificate " +
                          files.certificate);
    }
  }
  const auto permissions_ca = read_certificate("permissions CA certificate", files.permissions_ca);
  check_dates("permissions CA certificate", files.permissions_ca, permissions_ca.get(), now);
  const auto store = store_of(permissions_ca.get(), now);
  verified_content("governance", files.governance, store.get(), files.permissions_ca);
  const std::string permissions = verified_content("permissions", files.permissions, store.get(), files.permissions_ca);
  check_grant(files, permissions, subject_rfc2253(cert.get()), now);
}

void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files) {
  auto& p = qos.properties().properties();
  auto file = [](const std::string& path) { return "file://" + path; };
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(files.identity_ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(files.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(files.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(files.permissions_ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(files.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(files.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace rsms::dds
