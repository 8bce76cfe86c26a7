#!/usr/bin/env bash
# System tools some tests need beyond the venv: the ARM cross toolchain and qemu (GPAD on the
# paper's Cortex-A8), headless Chromium (the served Rerun viewer) and iproute2 (network
# namespaces; nftables: packet loss where the kernel has no netem). Installed with apt-get when running as root on Debian and missing; otherwise
# the tests that need them report what is missing. SIXTON_NO_APT=1 skips this step.
set -euo pipefail
[ "${SIXTON_NO_APT:-0}" = 1 ] && exit 0
need=()
command -v arm-linux-gnueabihf-gcc >/dev/null 2>&1 || need+=(gcc-arm-linux-gnueabihf libc6-dev-armhf-cross)
command -v qemu-arm >/dev/null 2>&1 || need+=(qemu-user)
command -v chromium >/dev/null 2>&1 || need+=(chromium)
command -v ip >/dev/null 2>&1 || need+=(iproute2)
command -v tc >/dev/null 2>&1 || need+=(iproute2)
command -v nft >/dev/null 2>&1 || need+=(nftables)  # packet loss on the namespace link where tc netem is missing
[ ${#need[@]} -eq 0 ] && exit 0
if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null 2>&1; then
  if [ "${CI:-}" = true ]; then   # under CI the tests need them: a skipped test proves nothing
    echo "[setup] error: test tools missing (${need[*]}) and not root or no apt-get to install them (CI=true)" >&2
    exit 1
  fi
  echo "[setup] test tools missing (${need[*]}): not root or no apt-get, so the tests that need them will say so" >&2
  exit 0
fi
echo "[setup] installing test tools with apt-get: ${need[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >/dev/null
apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
