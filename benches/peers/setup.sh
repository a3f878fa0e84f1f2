# Sourced by the side-by-side scripts: from the checkout, the Python packages
# named in $PEERS installed when missing, a temporary folder $tmp removed on
# exit, the release binary built ($bin) and `median NAME`, a criterion
# bench's median in nanoseconds.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
here=benches/peers
python3 -c "import ${PEERS// /, }" 2>/dev/null || pip install -q $PEERS
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cargo build --release -q --bin pendula
bin=target/release/pendula
median() {
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['median']['point_estimate'])" \
    "target/criterion/$1/new/estimates.json"
}
