#!/usr/bin/env bash
# Opens a real report.html in headless Chromium and checks that the page loads
# and that every image in it decodes (naturalWidth > 0).
# Usage: report_in_chromium_test.sh RIGCAL_BINARY DATASET WORKDIR
# Exit 77 (CTest: skipped) when Chromium is not installed.
set -euo pipefail
rigcal=$1 dataset=$2 work=$3
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ]; then echo "chromium not installed: skipped"; exit 77; fi
rm -rf "$work" && mkdir -p "$work"
"$rigcal" calibrate "$dataset" --out "$work/out" > "$work/calibrate.log" 2>&1
# A copy of the report with a probe that writes the verdict into the title.
probe='<script>window.addEventListener("load",function(){var im=document.images,ok=im.length>0;for(var i=0;i<im.length;i++){if(!im[i].complete||im[i].naturalWidth===0)ok=false;}document.title=(ok?"IMAGES_OK ":"IMAGES_BROKEN ")+im.length;});</script>'
html=$(cat "$work/out/report.html")
printf '%s\n' "${html/<\/body>/${probe}<\/body>}" > "$work/probe.html"
dom=$(timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$work/profile" --virtual-time-budget=10000 --dump-dom \
  "file://$work/probe.html" 2> "$work/chromium.log")
title=$(printf '%s' "$dom" | grep -o '<title>[^<]*</title>' || true)
echo "chromium: $title"
case "$title" in
  *"IMAGES_OK "*) n=${title#*IMAGES_OK }; n=${n%%<*}
     # 2 cameras x (residuals, coverage) + sigma bars + theta histogram
     [ "$n" -ge 6 ] || { echo "only $n images"; exit 1; }
     exit 0 ;;
  *) echo "report did not load with all images"; exit 1 ;;
esac
