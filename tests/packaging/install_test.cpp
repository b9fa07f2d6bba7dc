// Install and package (packaging/, docs/install.md): `cmake --install` into a temporary prefix, the installed tree
// run from a copy at another path with the source and build trees hidden (a private mount namespace with an empty
// tmpfs over them), its man pages against each command's --help, the Debian package's name, dependencies and
// contents, and the systemd units of the flight computer (systemd-analyze verify, the health role under a watchdog
// of the test's own NOTIFY_SOCKET).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/json_files.hpp"
#include "tests/support/notify_socket.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using rsms::test::read_text_file;
using rsms::test::run_process;

namespace {

const fs::path kSource = RSMS_SOURCE_DIR;
const fs::path kBuild = RSMS_BUILD_DIR;

// `cmake --install` of the build folder into `prefix` (stripped, as the package is).
void install_into(const fs::path& prefix) {
  const auto r = run_process(RSMS_CMAKE, {"--install", kBuild.string(), "--prefix", prefix.string(), "--strip"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

// The folders to hide: the source tree, and the build tree when it is not inside it.
std::vector<std::string> hidden_folders() {
  std::vector<std::string> out{kSource.string()};
  const auto rel = fs::relative(kBuild, kSource);
  if (rel.empty() || *rel.begin() == "..") out.push_back(kBuild.string());
  return out;
}

// Runs `program args` in a private mount namespace where every folder of hidden_folders() is an empty tmpfs, and
// without $RSMS_DDS_PROFILES (the profiles must come from the installed tree). Exit 97: a folder could not be hidden.
rsms::test::ProcessResult run_hidden(const std::string& program, const std::vector<std::string>& args) {
  const auto hide = hidden_folders();
  std::vector<std::string> argv{"-m",
                                "--propagation",
                                "private",
                                RSMS_SH,
                                "-c",
                                "n=$1; shift; while [ $n -gt 0 ]; do mount -t tmpfs tmpfs \"$1\" || exit 97; "
                                "shift; n=$((n-1)); done; exec " RSMS_ENV " -u RSMS_DDS_PROFILES \"$@\"",
                                "sh",
                                std::to_string(hide.size())};
  argv.insert(argv.end(), hide.begin(), hide.end());
  argv.push_back(program);
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(RSMS_UNSHARE, argv);
}

// The commands `rsms --help` lists (name and summary), without `help`.
std::vector<std::pair<std::string, std::string>> commands_of(const std::string& help) {
  std::vector<std::pair<std::string, std::string>> out;
  const auto start = help.find("Commands:\n");
  std::istringstream in(help.substr(start == std::string::npos ? help.size() : start + 10));
  const std::regex row("^  ([a-z][a-z-]*) +(.*)$");
  for (std::string line; std::getline(in, line) && !line.empty();) {
    std::smatch m;
    if (std::regex_match(line, m, row) && m[1] != "help") out.emplace_back(m[1], m[2]);
  }
  return out;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Every regular file below `root` whose bytes contain `needle`.
std::vector<fs::path> files_mentioning(const fs::path& root, const std::string& needle) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file() && !e.is_symlink() && contains(read_text_file(e.path()), needle)) out.push_back(e.path());
  }
  return out;
}

std::string unique_domain() { return std::to_string(60 + (getpid() + 97) % 150); }

// The value of `key=` in a unit file's text ("" when absent).
std::string unit_value(const std::string& unit, const std::string& key) {
  std::smatch m;
  return std::regex_search(unit, m, std::regex("(^|\n)" + key + "=([^\n]*)")) ? m[2].str() : std::string();
}

const std::vector<std::string> kServices{"rsms-acquisition.service", "rsms-estimation-primary.service",
                                         "rsms-estimation-backup.service", "rsms-health.service"};

}  // namespace

TEST(Install, TheInstalledTreeRunsFromACopyAtAnotherPathWithTheSourceAndBuildTreesHidden) {
  RSMS_VERIFIES("LLR-PKG-002", "LLR-PKG-001", "HLR-DEP-004");
  const fs::path root = rsms::test::fresh_temp_dir("rsms-install-");
  const fs::path installed = root / "prefix";
  const fs::path moved = root / "elsewhere" / "rsms";
  install_into(installed);
  for (const char* file :
       {"bin/rsms", "bin/rsms-flight", "share/rsms/dds/rsms_dds_profiles.xml",
        "share/rsms/dds/rsms_discovery_server.xml", "share/rsms/dds/security/governance.xml",
        "share/rsms/dds/security/make_test_pki.sh", "share/rsms/simulation/virtual_rig.yaml",
        "share/rsms/simulation/render.yaml", "share/rsms/simulation/fault_campaign.yaml",
        "share/rsms/systemd/rsms.default", "share/man/man1/rsms.1", "share/doc/rsms/README.md",
        "share/doc/rsms/docs/install.md", "share/doc/rsms/tools/docs/run.md", "lib/systemd/system/rsms.target"}) {
    EXPECT_TRUE(fs::is_regular_file(installed / file)) << file;
  }
  // The copy at another path, the installed tree removed: only the copy can serve.
  fs::create_directories(moved.parent_path());
  fs::copy(installed, moved, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
  fs::remove_all(installed);
  const std::string rsms = (moved / "bin/rsms").string();

  const auto absent = run_hidden(RSMS_SH, {"-c", "ls -A \"$0\" | wc -l", kSource.string()});
  if (absent.exit_code == 97 || absent.exit_code == 1) GTEST_SKIP() << "cannot hide the source tree: " << absent.output;
  ASSERT_EQ(absent.exit_code, 0) << absent.output;
  ASSERT_EQ(absent.output, "0\n") << "the source tree is still visible";

  const auto help = run_hidden(rsms, {"--help"});
  EXPECT_EQ(help.exit_code, 0) << help.output;
  EXPECT_TRUE(contains(help.output, "Commands:")) << help.output;
  const auto flight = run_hidden((moved / "bin/rsms-flight").string(), {"--help"});
  EXPECT_EQ(flight.exit_code, 0) << flight.output;
  EXPECT_TRUE(contains(flight.output, "usage: rsms-flight")) << flight.output;
  // The default fault plan is the copy's own.
  const auto campaign_help = run_hidden(rsms, {"campaign", "--help"});
  EXPECT_EQ(campaign_help.exit_code, 0) << campaign_help.output;
  EXPECT_TRUE(
      contains(campaign_help.output, "(=" + (moved / "share/rsms/simulation/fault_campaign.yaml").string() + ")"))
      << campaign_help.output;

  // A short run of the whole chain on the virtual rig: the QoS profiles and the rig's configuration from the copy.
  const std::string domain = unique_domain();
  const std::string partition = "rsms-install-" + std::to_string(getpid());
  const fs::path summary = root / "run.json";
  const auto run = run_hidden(rsms, {"run", "--duration", "3", "--domain", domain, "--partition", partition,
                                     "--summary-json", summary.string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = rsms::test::parse_json(read_text_file(summary), summary.string());
  EXPECT_GT(j.at("triggers").get<long long>(), 60) << j.dump();  // 3 s at 293 rpm, 7 per revolution: ~100
  EXPECT_TRUE(j.at("counters_add_up").get<bool>()) << j.dump();
  EXPECT_EQ(j.at("samples").at("valid").get<long long>(), j.at("triggers").get<long long>()) << j.dump();

  // The fault campaign on the installed default plan: its first fault (a camera stall at 3-4 s) is detected.
  const auto faults =
      run_hidden(rsms, {"campaign", "--duration", "5", "--quiet", "--domain", domain, "--partition", partition});
  EXPECT_EQ(faults.exit_code, 0) << faults.output;
  EXPECT_TRUE(std::regex_search(faults.output, std::regex("left camera stalled +camera_stall +DETECTED")))
      << faults.output;
  EXPECT_TRUE(contains(faults.output, "counters add up: yes")) << faults.output;

  // No installed file names the source or the build tree: the stripped executable included, unless it is
  // instrumented (sanitizers and coverage keep the build's paths as data).
  for (const auto& folder : hidden_folders()) {
    auto mentions = files_mentioning(moved, folder);
    if (RSMS_INSTRUMENTED_BUILD) {
      std::erase(mentions, moved / "bin/rsms");
      std::erase(mentions, moved / "bin/rsms-flight");
    }
    EXPECT_TRUE(mentions.empty()) << mentions.front() << " names " << folder;
  }
  fs::remove_all(root);
}

// Every compile definition of a non-test target that names the source or the build tree: none (the data files are
// found beside the executable instead). Test, benchmark and fuzz targets may name them: they only run in the build.
TEST(Install, NoTargetThatIsInstalledCompilesInASourceOrBuildPath) {
  RSMS_VERIFIES("LLR-PKG-001");
  const auto commands = nlohmann::json::parse(read_text_file(kBuild / "compile_commands.json"));
  ASSERT_GT(commands.size(), 100u);
  const auto literal = [](const std::string& s) {
    return std::regex_replace(s, std::regex("[.^$|()\\[\\]{}*+?\\\\]"), "\\$&");
  };
  const std::regex definition("-D[A-Za-z0-9_]+=\\\\?\"?(" + literal(kSource.string()) + "|" + literal(kBuild.string()) +
                              ")");
  int checked = 0;
  for (const auto& c : commands) {
    const std::string file = fs::relative(c.at("file").get<std::string>(), kSource).string();
    if (file.starts_with("tests/") || file.starts_with("bench/") || file.starts_with("fuzz/") ||
        file.starts_with("..") || file.starts_with("build")) {
      continue;
    }
    ++checked;
    EXPECT_FALSE(std::regex_search(c.at("command").get<std::string>(), definition)) << file;
  }
  EXPECT_GT(checked, 100);
}

TEST(Install, EveryCommandHasAManPageMadeFromItsHelp) {
  RSMS_VERIFIES("LLR-PKG-003");
  const fs::path prefix = rsms::test::fresh_temp_dir("rsms-man-");
  install_into(prefix);
  const std::string rsms = (prefix / "bin/rsms").string();
  const auto help = run_process(rsms, {"--help"});
  ASSERT_EQ(help.exit_code, 0) << help.output;
  const auto commands = commands_of(help.output);
  ASSERT_GE(commands.size(), 15u) << help.output;
  const std::string top = read_text_file(prefix / "share/man/man1/rsms.1");
  EXPECT_TRUE(contains(top, ".TH RSMS \"1\"")) << top.substr(0, 300);
  for (const auto& [name, summary] : commands) {
    const fs::path page = prefix / "share/man/man1" / ("rsms-" + name + ".1");
    ASSERT_TRUE(fs::is_regular_file(page)) << page;
    std::string text = read_text_file(page);
    std::string title = "RSMS-" + name;
    for (auto& ch : title) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    EXPECT_TRUE(contains(text, ".TH " + title + " \"1\"")) << page;
    EXPECT_TRUE(contains(text, "\n.SH NAME\nrsms-" + name + " \\- ")) << page;
    EXPECT_TRUE(contains(top, name)) << "rsms.1 does not list " << name;
    // Every option the command's --help names is on its page (help2man escapes '-' as "\-").
    text = std::regex_replace(text, std::regex("\\\\-"), "-");
    const auto sub = run_process(rsms, {name, "--help"});
    ASSERT_EQ(sub.exit_code, 0) << sub.output;
    const std::regex option("--[a-z][a-z0-9-]+");
    int options = 0;
    for (auto it = std::sregex_iterator(sub.output.begin(), sub.output.end(), option); it != std::sregex_iterator();
         ++it, ++options) {
      EXPECT_TRUE(contains(text, it->str())) << page << " lacks " << it->str();
    }
    EXPECT_GT(options, 0) << name;
  }
  // The flight executable's page, from its own --help.
  const std::string flight = read_text_file(prefix / "share/man/man1/rsms-flight.1");
  EXPECT_TRUE(contains(flight, ".TH RSMS-FLIGHT \"1\"")) << flight.substr(0, 300);
  for (const char* option : {"\\-\\-config", "\\-\\-check\\-config"}) EXPECT_TRUE(contains(flight, option)) << option;
  // The defaults the help printed from the build tree name the installed prefix instead.
  EXPECT_TRUE(contains(read_text_file(prefix / "share/man/man1/rsms-campaign.1"),
                       (prefix / "share/rsms/simulation/fault_campaign.yaml").string()));
  EXPECT_TRUE(files_mentioning(prefix / "share/man", kBuild.string()).empty());
  fs::remove_all(prefix);
}

TEST(Package, TheDebIsNamedForItsVersionWithItsDependenciesAndEveryInstalledFile) {
  RSMS_VERIFIES("LLR-PKG-004", "HLR-DEP-004");
  const fs::path out = rsms::test::fresh_temp_dir("rsms-deb-");
  const auto made =
      run_process(RSMS_CPACK, {"-G", "DEB", "--config", (kBuild / "CPackConfig.cmake").string(), "-B", out.string()});
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const fs::path deb = out / ("rsms_" RSMS_VERSION "_amd64.deb");
  ASSERT_TRUE(fs::is_regular_file(deb)) << made.output;
  std::printf("%s: %ju bytes\n", deb.filename().c_str(), static_cast<std::uintmax_t>(fs::file_size(deb)));

  const auto field = [&](const char* name) {
    const auto r = run_process(RSMS_DPKG_DEB, {"-f", deb.string(), name});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.output;
  };
  EXPECT_EQ(field("Package"), "rsms\n");
  EXPECT_EQ(field("Version"), RSMS_VERSION "\n");
  EXPECT_EQ(field("Architecture"), "amd64\n");
  EXPECT_FALSE(field("Maintainer").empty());
  // The dependencies come from the executable's shared libraries (dpkg-shlibdeps), with their versions.
  const std::string depends = field("Depends");
  for (const char* package : {"libfastrtps2.9 (>=", "libfastcdr1 (>=", "libopencv-core406 (>=", "libyaml-cpp0.7 (>=",
                              "libboost-program-options1.74.0 (>=", "libsystemd0",
                              "libssl3 (>=", "libsqlite3-0 (>=", "libc6 (>=", "libstdc++6 (>="}) {
    EXPECT_TRUE(contains(depends, package)) << package << " not in Depends: " << depends;
  }
  const auto info = run_process(RSMS_DPKG_DEB, {"-I", deb.string()});
  EXPECT_EQ(info.exit_code, 0) << info.output;
  EXPECT_TRUE(contains(info.output, "Installed-Size:")) << info.output;
  // The maintainer scripts that make systemd read the units (nothing enabled or started).
  EXPECT_TRUE(std::regex_search(info.output, std::regex(" postinst +#!/bin/sh"))) << info.output;
  EXPECT_TRUE(std::regex_search(info.output, std::regex(" postrm +#!/bin/sh"))) << info.output;

  // Every file `cmake --install` puts in a prefix is in the package under /usr.
  const auto listing = run_process(RSMS_DPKG_DEB, {"-c", deb.string()});
  ASSERT_EQ(listing.exit_code, 0) << listing.output;
  const fs::path prefix = out / "prefix";
  install_into(prefix);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(prefix)) {
    if (!e.is_regular_file()) continue;
    ++files;
    const std::string in_deb = " ./usr/" + fs::relative(e.path(), prefix).string() + "\n";
    EXPECT_TRUE(contains(listing.output, in_deb)) << in_deb << " not in the package";
  }
  EXPECT_GT(files, 40);
  // The package's units start /usr/bin/rsms, its man pages name /usr/share/rsms.
  const fs::path unpacked = out / "unpacked";
  ASSERT_EQ(run_process(RSMS_DPKG_DEB, {"-x", deb.string(), unpacked.string()}).exit_code, 0);
  EXPECT_EQ(unit_value(read_text_file(unpacked / "usr/lib/systemd/system/rsms-health.service"), "ExecStart"),
            "/usr/bin/rsms health $RSMS_HEALTH_OPTIONS");
  EXPECT_TRUE(contains(read_text_file(unpacked / "usr/share/man/man1/rsms-campaign.1"),
                       "/usr/share/rsms/simulation/fault_campaign.yaml"));
  fs::remove_all(out);
}

TEST(SystemdUnits, EveryRoleHasAUnitThatRestartsItAndSystemdAnalyzeVerifiesThem) {
  RSMS_VERIFIES("LLR-PKG-005", "HLR-DEP-005");
  const std::string analyze = RSMS_SYSTEMD_ANALYZE;
  if (analyze.empty() || !fs::exists(analyze)) GTEST_SKIP() << "systemd-analyze is not installed (package systemd)";
  const fs::path prefix = rsms::test::fresh_temp_dir("rsms-units-");
  install_into(prefix);
  const fs::path units = prefix / "lib/systemd/system";
  const std::string bin = (prefix / "bin/rsms").string();
  const std::vector<std::string> roles{"acquisition", "estimation --role primary", "estimation --role backup",
                                       "health"};
  std::vector<std::string> paths;
  for (std::size_t i = 0; i < kServices.size(); ++i) {
    const std::string unit = read_text_file(units / kServices[i]);
    EXPECT_EQ(unit_value(unit, "Restart"), "always") << kServices[i];
    EXPECT_EQ(unit_value(unit, "StartLimitIntervalSec"), "0") << kServices[i];  // restarted without end
    EXPECT_TRUE(unit_value(unit, "ExecStart").starts_with(bin + " " + roles[i] + " $RSMS_")) << kServices[i];
    paths.push_back((units / kServices[i]).string());
  }
  // The roles whose process has a health loop stroke systemd's watchdog; estimation has none (its backup covers it).
  for (const char* watched : {"rsms-acquisition.service", "rsms-health.service"}) {
    const std::string unit = read_text_file(units / watched);
    EXPECT_EQ(unit_value(unit, "WatchdogSec"), "2s") << watched;
    EXPECT_EQ(unit_value(unit, "NotifyAccess"), "main") << watched;
  }
  EXPECT_TRUE(contains(read_text_file(units / "rsms.target"), "Wants=" + std::string("rsms-acquisition.service")));
  paths.push_back((units / "rsms.target").string());

  // systemd-analyze verify: syntax, the executables, the man pages the units name (MANPATH: the prefix's).
  const std::string manpath = "MANPATH=" + (prefix / "share/man").string();
  const auto verify = run_process(RSMS_ENV, [&] {
    std::vector<std::string> a{manpath, analyze, "verify"};
    a.insert(a.end(), paths.begin(), paths.end());
    return a;
  }());
  EXPECT_EQ(verify.exit_code, 0) << verify.output;
  EXPECT_EQ(verify.output, "") << verify.output;
  // The check can fail: a unit whose executable is not there is refused, naming it.
  const fs::path broken = prefix / "rsms-broken.service";
  std::ofstream(broken) << std::regex_replace(read_text_file(units / "rsms-health.service"),
                                              std::regex("ExecStart=[^ ]+"), "ExecStart=/nonexistent/rsms");
  const auto refused = run_process(RSMS_ENV, {manpath, analyze, "verify", broken.string()});
  EXPECT_NE(refused.exit_code, 0) << refused.output;
  EXPECT_TRUE(contains(refused.output, "/nonexistent/rsms")) << refused.output;
  fs::remove_all(prefix);
}

// The health role as its unit starts it (the installed unit's ExecStart, WATCHDOG_USEC from its WatchdogSec=): it
// strokes the NOTIFY_SOCKET every 0.1 s; a unit interval too short for that stroke period stops the start.
TEST(SystemdUnits, TheHealthRoleStartedAsItsUnitSaysStrokesSystemdsWatchdog) {
  RSMS_VERIFIES("LLR-PKG-007", "LLR-PKG-006", "HLR-DEP-005");
  const fs::path prefix = rsms::test::fresh_temp_dir("rsms-health-unit-");
  install_into(prefix);
  const std::string unit = read_text_file(prefix / "lib/systemd/system/rsms-health.service");
  ASSERT_EQ(unit_value(unit, "WatchdogSec"), "2s");
  std::string exec = unit_value(unit, "ExecStart");
  const std::string options = " $RSMS_HEALTH_OPTIONS";
  ASSERT_TRUE(exec.ends_with(options)) << exec;
  exec.resize(exec.size() - options.size());
  std::vector<std::string> argv;
  std::istringstream words(exec);
  for (std::string w; words >> w;) argv.push_back(w);
  const std::string program = argv.front();
  argv.erase(argv.begin());
  for (const std::string& extra :
       {std::string("--duration"), std::string("1.5"), std::string("--quiet"), std::string("--domain"), unique_domain(),
        std::string("--partition"), "rsms-health-unit-" + std::to_string(getpid())}) {
    argv.push_back(extra);
  }

  const rsms::test::NotifySocket socket;  // $NOTIFY_SOCKET for the child
  rsms::test::ChildProcess health(RSMS_ENV, [&] {
    std::vector<std::string> a{"WATCHDOG_USEC=2000000", program};
    a.insert(a.end(), argv.begin(), argv.end());
    return a;
  }());
  const auto strokes = socket.receive_for(2500ms);
  const auto ended = health.wait(10);
  EXPECT_EQ(ended.exit_code, 0) << ended.output;
  int watchdog = 0;
  for (const auto& m : strokes) watchdog += m.text == "WATCHDOG=1" ? 1 : 0;
  std::printf("rsms health as its unit starts it: %d WATCHDOG=1 in 1.5 s\n", watchdog);
  EXPECT_GE(watchdog, 8);   // one every 0.1 s for about 1.5 s, less start-up
  EXPECT_LE(watchdog, 20);  // not faster than the period (the run ends a little after its 1.5 s)

  // WatchdogSec=150ms: half is 75 ms, below the 0.1 s stroke period.
  rsms::test::ChildProcess refused(RSMS_ENV, [&] {
    std::vector<std::string> a{"WATCHDOG_USEC=150000", program};
    a.insert(a.end(), argv.begin(), argv.end());
    return a;
  }());
  const auto r = refused.wait(10);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output,
                       "external_watchdog_period_s is 100 ms, more than half the systemd watchdog interval "
                       "(WatchdogSec= 150 ms, bound 75 ms)"))
      << r.output;
  fs::remove_all(prefix);
}
