#!/bin/sh
# The package on a clean Debian 12 root (issue 17 item 6), for tests/packaging/clean_root_test.cpp. As root.
#   clean_root.sh ensure CACHE
#       CACHE/root: `debootstrap --variant=minbase bookworm` made once and kept (outside the repository, e.g.
#       /var/cache/rsms/clean-root), under a lock so that parallel runs make it once.
#   clean_root.sh install CACHE WORK DEB DOMAIN
#       In a private mount namespace: an overlay of CACHE/root (never changed) with WORK as its upper layer, then in
#       a chroot `apt-get install ./DEB` (its dependencies from the Debian mirror; the downloaded .debs kept in
#       CACHE/archives for the next run) and `rsms run` from the installed files on DDS domain DOMAIN. Prints
#       "t_install_start S", "t_installed S" and then the run's lines (S: seconds since the epoch).
set -eu
mirror=http://deb.debian.org/debian
case "$1" in
ensure)
  cache=$2
  mkdir -p "$cache"
  exec 9>"$cache/lock"
  flock 9
  if [ ! -x "$cache/root/usr/bin/apt-get" ]; then
    rm -rf "$cache/root.partial"
    debootstrap --variant=minbase bookworm "$cache/root.partial" "$mirror" >"$cache/debootstrap.log" 2>&1 ||
      { tail -n 20 "$cache/debootstrap.log" >&2; exit 1; }
    mv "$cache/root.partial" "$cache/root"
  fi
  mkdir -p "$cache/archives/partial"
  echo "clean root: $cache/root"
  ;;
install)
  cache=$2 work=$3 deb=$4 domain=$5
  mkdir -p "$work/upper" "$work/overlay" "$work/root"
  exec unshare -m --propagation private sh -eu -c '
    cache=$1 work=$2 deb=$3 domain=$4 root=$2/root
    mount -t overlay overlay -o "lowerdir=$cache/root,upperdir=$work/upper,workdir=$work/overlay" "$root"
    mount -t proc proc "$root/proc"
    mount --rbind /dev "$root/dev"
    mount --bind "$cache/archives" "$root/var/cache/apt/archives"
    cp /etc/resolv.conf "$root/etc/resolv.conf"
    cp "$deb" "$root/tmp/"
    name=$(basename "$deb")
    chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin DEBIAN_FRONTEND=noninteractive sh -eu -c "
      apt-get -q update >/tmp/apt-update.log 2>&1 || { cat /tmp/apt-update.log; exit 1; }
      echo t_install_start \$(date +%s.%N)
      apt-get -y -q --no-install-recommends install /tmp/$name >/tmp/apt-install.log 2>&1 ||
        { tail -n 30 /tmp/apt-install.log; exit 1; }
      echo t_installed \$(date +%s.%N)
      command -v rsms
      exec rsms run --duration 3 --domain $domain --partition rsms-clean-root
    "
  ' sh "$cache" "$work" "$deb" "$domain"
  ;;
*)
  echo "usage: clean_root.sh ensure CACHE | install CACHE WORK DEB DOMAIN" >&2
  exit 2
  ;;
esac
