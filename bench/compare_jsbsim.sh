#!/usr/bin/env bash
# Side-by-side speed of our Skyship-500 and JSBSim's Zeppelin NT (ZLT-NT), 600 s of simulated time
# at 120 Hz each, no output files. Creates a local virtual environment with the `jsbsim` package,
# builds `airship` in release mode, then runs bench/compare_jsbsim.py (see bench/README.md).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
venv="$here/.venv-jsbsim"
if [[ ! -x $venv/bin/python ]]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check jsbsim
cargo build --release --quiet --manifest-path "$root/Cargo.toml"
exec "$venv/bin/python" "$here/compare_jsbsim.py" "$root/target/release/airship" "$@"
