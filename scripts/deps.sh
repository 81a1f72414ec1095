# Sourced by the quick-start scripts: installs the Debian packages that are missing.
# Usage: parallax_require_packages pkg...
parallax_require_packages() {
  local missing=()
  local pkg
  for pkg in "$@"; do
    # Compared as a captured string, not piped into grep -q (a race under pipefail).
    if [[ "$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)" != *"install ok installed"* ]]; then
      missing+=("$pkg")
    fi
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    return 0
  fi
  echo "parallax: installing missing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
      sudo="sudo"
    else
      echo "parallax: need root (or sudo) to install: ${missing[*]}" >&2
      return 1
    fi
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# What building and testing Parallax needs.
PARALLAX_BUILD_PACKAGES=(cmake make g++ pkg-config libeigen3-dev libgtest-dev libbenchmark-dev)
