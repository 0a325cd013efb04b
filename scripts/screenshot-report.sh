#!/usr/bin/env bash
# Renders REPORT_DIR/index.html in headless Chromium at 1400 px width into
# PNG screenshots under OUT_DIR, and checks that no table is wider than the
# page's content column.
#
#   scripts/screenshot-report.sh REPORT_DIR OUT_DIR
#
# Writes OUT_DIR/index-top.png (1400x2400, what a reader sees first),
# OUT_DIR/index-full.png (the whole page, up to 16000 px tall) and
# OUT_DIR/table-widths.txt (one line per table). Exits 0 with
# "chromium not installed, skipped" when neither `chromium` nor
# `chromium-browser` exists, 1 naming the widest table when a table
# overflows, 2 on bad arguments or a failed render.
#
# The measuring script is appended to a temporary copy of index.html; the
# report itself is never changed.
set -euo pipefail

WIDTH=1400
TOP_HEIGHT=2400
MAX_HEIGHT=16000

if [ "$#" -ne 2 ]; then
    echo "usage: $0 REPORT_DIR OUT_DIR" >&2
    exit 2
fi
report_dir=$1
out_dir=$2
index="$report_dir/index.html"
if [ ! -f "$index" ]; then
    echo "error: $index not found" >&2
    exit 2
fi

chrome=""
for c in chromium chromium-browser; do
    if command -v "$c" >/dev/null 2>&1; then
        chrome=$c
        break
    fi
done
if [ -z "$chrome" ]; then
    echo "chromium not installed, skipped"
    exit 0
fi

mkdir -p "$out_dir"
out_dir=$(cd "$out_dir" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The copy sits beside the report so relative links still resolve (in the
# temporary folder when the report's folder is read-only).
probe="$report_dir/.screenshot-probe-$$.html"
if ! : >"$probe" 2>/dev/null; then
    probe="$tmp/probe.html"
fi
trap 'rm -rf "$tmp"; rm -f "$probe"' EXIT

run_chrome() {
    # --user-data-dir keeps runs independent of any profile on the machine. A loaded
    # machine can make one headless run time out or crash: up to three tries.
    local try
    for try in 1 2 3; do
        if timeout 120 "$chrome" --headless --no-sandbox --disable-gpu --hide-scrollbars \
            --user-data-dir="$tmp/profile-$try" --run-all-compositor-stages-before-draw \
            --virtual-time-budget=5000 "$@" 2>"$tmp/chrome.log"; then
            return 0
        fi
        echo "chromium attempt $try failed; retrying" >&2
    done
    return 1
}

{
    cat "$index"
    cat <<'JS'
<script>
(function () {
  function measure() {
    var body = document.body;
    var cs = getComputedStyle(body);
    var column = body.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight);
    var lines = ["PAGE " + document.documentElement.scrollHeight + " " +
                 document.documentElement.scrollWidth + " " + window.innerWidth +
                 " COLUMN " + Math.round(column)];
    var tables = document.querySelectorAll("table");
    for (var i = 0; i < tables.length; i++) {
      var t = tables[i];
      var w = Math.max(t.scrollWidth, t.getBoundingClientRect().width);
      // a table inside a scrolling wrapper overflows when the wrapper scrolls
      var wrap = t.parentElement;
      if (wrap && wrap.classList.contains("table-wrap")) { w = Math.max(w, wrap.scrollWidth); }
      var cap = t.querySelector("caption");
      var name = cap ? cap.textContent.replace(/\s+/g, " ").trim() : "(no caption)";
      lines.push("TABLE " + (i + 1) + " " + Math.round(w) + " " + Math.round(column) + " " + name);
    }
    var pre = document.createElement("pre");
    pre.id = "screenshot-probe";
    pre.textContent = "\n" + lines.join("\n") + "\n";
    body.appendChild(pre);
  }
  // table widths do not wait for images: measure once the DOM is parsed
  if (document.readyState !== "loading") { measure(); } else { document.addEventListener("DOMContentLoaded", measure); }
})();
</script>
JS
} >"$probe"

page=""
for attempt in 1 2 3; do
    if ! run_chrome --window-size="$WIDTH,$TOP_HEIGHT" --dump-dom "file://$(cd "$(dirname "$probe")" && pwd)/$(basename "$probe")" >"$tmp/dom.html"; then
        echo "error: chromium failed to render $index (see below)" >&2
        cat "$tmp/chrome.log" >&2
        exit 2
    fi
    grep -E '^(PAGE|TABLE) ' "$tmp/dom.html" >"$out_dir/table-widths.txt" || true
    page=$(grep -E '^PAGE ' "$out_dir/table-widths.txt" || true)
    [ -n "$page" ] && break
    echo "the measuring script did not run (attempt $attempt); retrying" >&2
done
if [ -z "$page" ]; then
    echo "error: the measuring script did not run" >&2
    exit 2
fi
height=$(echo "$page" | awk '{print $2}')
[ "$height" -gt "$MAX_HEIGHT" ] && height=$MAX_HEIGHT

url="file://$(cd "$report_dir" && pwd)/index.html"
run_chrome --window-size="$WIDTH,$TOP_HEIGHT" --screenshot="$out_dir/index-top.png" "$url" >/dev/null
run_chrome --window-size="$WIDTH,$height" --screenshot="$out_dir/index-full.png" "$url" >/dev/null
echo "screenshots: $out_dir/index-top.png, $out_dir/index-full.png (${WIDTH}x$height)"

widest=$(grep -E '^TABLE ' "$out_dir/table-widths.txt" | sort -k3,3nr | head -n 1 || true)
overflow=$(grep -E '^TABLE ' "$out_dir/table-widths.txt" | awk '$3 > $4 + 1' || true)
count=$(grep -cE '^TABLE ' "$out_dir/table-widths.txt" || true)
column=$(echo "$page" | awk '{print $6}')
if [ -n "$overflow" ]; then
    n=$(echo "$overflow" | wc -l)
    echo "FAIL: $n of $count tables are wider than the ${column} px content column at ${WIDTH} px:"
    echo "$overflow" | awk '{w=$3; c=$4; $1=$2=$3=$4=""; sub(/^ +/, ""); printf "  %s px: %s\n", w, $0}'
    echo "widest: $(echo "$widest" | awk '{w=$3; $1=$2=$3=$4=""; sub(/^ +/, ""); printf "table %s px: %s", w, $0}')"
    exit 1
fi
echo "ok: all $count tables fit the ${column} px content column at ${WIDTH} px"
