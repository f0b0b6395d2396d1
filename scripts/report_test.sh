#!/usr/bin/env bash
# `sweep report` in a real browser: the pages of three committed results directories (a grid
# study with out-of-regime points, a Monte Carlo study with its statistics, an optimization)
# opened in headless Chromium (Debian's `chromium`, installed here when missing: CI runs this
# as root, as the SLURM selftest). Fails if a page logs a console message, if an embedded
# figure does not decode (checked by scripts/report_check.py in a page of the same origin,
# served on localhost), or if the screenshot of a page's figures is blank.
#
#   scripts/report_test.sh
#
# About 1 min when Chromium is installed, plus its installation (~1-2 min) when not.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v chromium > /dev/null; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "report_test: needs Debian's chromium (apt-get install chromium), or run as root to install it" >&2
    exit 1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium > /dev/null \
    || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium > /dev/null; }
fi

cargo build --release --locked --bin sweep
sweep="$PWD/target/release/sweep"
tmp="$(mktemp -d)"
server=""
trap '[ -n "$server" ] && kill "$server" 2> /dev/null; [ -n "${KEEP:-}" ] || rm -rf "$tmp"' EXIT

# Copies of the committed tables (the figures are drawn by `sweep report` where the
# directory has none: guideway_length's are not committed).
for d in guideway_length dispersion robust_launcher; do
  mkdir -p "$tmp/site/$d"
  cp results/$d/*.csv results/$d/*.json "$tmp/site/$d/" 2> /dev/null || true
  if [ -d results/$d/figures ]; then cp -r results/$d/figures "$tmp/site/$d/"; fi
  "$sweep" report "$tmp/site/$d" --study studies/$d.toml --quiet
done

python3 scripts/report_check.py --serve "$tmp/site" --port-file "$tmp/port" &
server=$!
for _ in $(seq 50); do [ -s "$tmp/port" ] && break; sleep 0.1; done
port="$(cat "$tmp/port")"

# The flags the machine's notes give for a closed network (no background connections).
chrome=(chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run
  --disable-background-networking --disable-component-update --disable-sync
  --user-data-dir="$tmp/profile" --enable-logging=stderr --v=0 --window-size=1280,1600)

# First that the checks can fail: a copy of a page with its first figure's data cut short
# and a script error must give a failed verdict and a console message.
mkdir -p "$tmp/site/broken"
python3 - "$tmp/site/guideway_length/report.html" "$tmp/site/broken/report.html" <<'PY'
import sys
html = open(sys.argv[1]).read()
i = html.index("base64,") + len("base64,")
html = html[:i] + "AAAA" + html[i + 400:]
html = html.replace("</body>", "<script>no_such_function();</script></body>")
open(sys.argv[2], "w").write(html)
PY
"${chrome[@]}" --virtual-time-budget=10000 --dump-dom "http://127.0.0.1:$port/check.html?page=broken/report.html" \
  > "$tmp/broken.dom" 2> "$tmp/broken.log" || true
if ! grep -q 'id="out">REPORT-CHECK failed images=5 broken=1' "$tmp/broken.dom" || ! grep -q CONSOLE "$tmp/broken.log"; then
  echo "report_test: the check passes a broken page (verdict: $(grep -o 'id="out">[^<]*' "$tmp/broken.dom"))"
  exit 1
fi
echo "report_test: a broken page fails the check (one figure broken, a console error)"

fail=0
for d in guideway_length dispersion robust_launcher; do
  check="http://127.0.0.1:$port/check.html?page=$d/report.html"
  # Every figure decoded (the checking page loads the report in a frame and writes what it
  # found into its DOM), and no console message (a script error, a resource refused).
  "${chrome[@]}" --virtual-time-budget=10000 --dump-dom "$check" > "$tmp/$d.dom" 2> "$tmp/$d.log" \
    || { cat "$tmp/$d.log"; fail=1; }
  verdict="$(grep -o 'id="out">REPORT-CHECK[^<]*' "$tmp/$d.dom" | sed "s/^id=.out.>//" || true)"
  echo "report_test: $d: ${verdict:-REPORT-CHECK no verdict}"
  case "$verdict" in *" ok "*) ;; *) fail=1 ;; esac
  if grep -q "CONSOLE" "$tmp/$d.log"; then
    echo "report_test: $d: console messages:"; grep "CONSOLE" "$tmp/$d.log"; fail=1
  fi
  # The screenshot of the frame scrolled to the figures shows one.
  "${chrome[@]}" --virtual-time-budget=10000 --screenshot="$tmp/$d.png" "$check" > /dev/null 2>&1 || fail=1
  python3 scripts/report_check.py --screenshot "$tmp/$d.png" || fail=1
  if [ -n "${KEEP:-}" ]; then echo "  kept in $tmp"; fi
done
exit $fail
