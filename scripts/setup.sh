#!/usr/bin/env bash
# Installs exactly the Debian packages that swingup's build, tests and reports need.
# Idempotent: when everything is present it only checks (dpkg-query) and returns.
# Usage: scripts/setup.sh [--with-mpi] [--with-bench-tools] [--with-peers] [--with-browser] [--with-fuzz]
set -euo pipefail

packages=(
  cmake g++ make            # toolchain
  libeigen3-dev             # Eigen 3.4: fixed-size linear algebra
  libsundials-dev           # SUNDIALS 6.4: ARKODE integrators
  libboost-dev              # Boost 1.74, header-only Odeint: the closed loop's RK4 and the objective's fixed-size steppers
  libbenchmark-dev          # Google Benchmark 1.7
  catch2                    # Catch2 2.13 (v2 single header)
  libtomlplusplus-dev       # toml++: config files
  nlohmann-json3-dev        # nlohmann-json: machine-readable outputs
  libcli11-dev              # CLI11: the swingup command line
  librandom123-dev          # Random123: counter-based RNG (Philox) for sweeps
  zlib1g-dev                # zlib: a sweep's final rows are gzip (trials.jsonl.gz)
  liblapack-dev             # LAPACK: ordered Schur for the Riccati equation
  coinor-libipopt-dev       # Ipopt: the multiple-shooting NLP of collocate (sparse interior point, MUMPS)
  pkg-config                # finds Ipopt for CMake
  python3                   # test helpers read the JSON outputs
  gnuplot-nox               # report figures (SVG)
)
for arg in "$@"; do
  case "$arg" in
    --with-mpi) packages+=(libopenmpi-dev openmpi-bin) ;;
    --with-bench-tools) packages+=(libbenchmark-tools python3-scipy python3-numpy) ;;  # compare.py, the reference of swingup bench-compare
    --with-peers) packages+=(python3-scipy python3-numpy libpagmo-dev python3-sympy python3-pandas python3-matplotlib python3-yaml) ;;  # bench/peers: their RealAIGym code too
    --with-browser) packages+=(chromium) ;;  # tests/cli/report_browser.sh renders the report
    --with-fuzz) packages+=(clang libclang-rt-14-dev) ;;  # scripts/fuzz.sh: libFuzzer, ASan, UBSan
    *) echo "setup.sh: unknown option '$arg' (allowed: --with-mpi, --with-bench-tools, --with-peers, --with-browser, --with-fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup.sh: installing ${missing[*]}" >&2
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
