#!/usr/bin/env bash
# Opens a real report.html in headless Chromium: the page loads, every image decodes
# (naturalWidth > 0), and every plot shows data inside its frame: at least 0.1% of the
# pixels of its inner 80% x 80% are coloured (the data are drawn in colour; axes, grid and
# text are black or grey, so a plot with axes but no data fails). Then takes
# a screenshot of the page, which must be a PNG of at least 20 KB (a blank page is ~5 KB).
# Usage: report_in_chromium_test.sh RIGCAL_BINARY DATASET WORKDIR
# Exit 77 (CTest: skipped) when Chromium is not installed.
set -euo pipefail
rigcal=$1 dataset=$2 work=$3
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ]; then echo "chromium not installed: skipped"; exit 77; fi
rm -rf "$work" && mkdir -p "$work"
"$rigcal" calibrate "$dataset" --out "$work/out" > "$work/calibrate.log" 2>&1
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --hide-scrollbars --user-data-dir="$work/profile")
# A copy of the report with a probe that writes the verdict into the title: per image, the
# share of coloured pixels in its inner region (the plots are data URIs: same origin, so a
# canvas may read them).
probe='<script>window.addEventListener("load",function(){var im=document.images,ok=im.length>0,worst=1;for(var i=0;i<im.length;i++){var m=im[i];if(!m.complete||m.naturalWidth===0){ok=false;continue;}var c=document.createElement("canvas");c.width=m.naturalWidth;c.height=m.naturalHeight;var g=c.getContext("2d");g.drawImage(m,0,0);var x0=Math.floor(0.1*c.width),y0=Math.floor(0.1*c.height),w=Math.floor(0.8*c.width),h=Math.floor(0.8*c.height);var d=g.getImageData(x0,y0,w,h).data,ink=0;for(var k=0;k<d.length;k+=4){if(Math.max(d[k],d[k+1],d[k+2])-Math.min(d[k],d[k+1],d[k+2])>40)ink++;}var f=ink/(w*h);worst=Math.min(worst,f);if(f<0.001)ok=false;}document.title=(ok?"IMAGES_OK ":"IMAGES_BROKEN ")+im.length+" min_ink "+worst.toFixed(4);});</script>'
html=$(cat "$work/out/report.html")
printf '%s\n' "${html/<\/body>/${probe}<\/body>}" > "$work/probe.html"
dom=$(timeout 120 "$chromium" "${flags[@]}" --virtual-time-budget=10000 --dump-dom \
  "file://$work/probe.html" 2> "$work/chromium.log")
title=$(printf '%s' "$dom" | grep -o '<title>[^<]*</title>' || true)
echo "chromium: $title"
case "$title" in
  *"IMAGES_OK "*) n=${title#*IMAGES_OK }; n=${n%% *}
     # 2 cameras x (residuals, coverage, RMS per frame) + sigma bars + theta histogram
     [ "$n" -ge 8 ] || { echo "only $n images"; exit 1; } ;;
  *) echo "report did not load with all images inked"; exit 1 ;;
esac
timeout 120 "$chromium" "${flags[@]}" --window-size=1200,3400 \
  --screenshot="$work/report.png" "file://$work/out/report.html" >> "$work/chromium.log" 2>&1
size=$(stat -c %s "$work/report.png" 2>/dev/null || echo 0)
echo "screenshot: $work/report.png, $size bytes"
[ "$(head -c 4 "$work/report.png" | tail -c 3)" = "PNG" ] || { echo "the screenshot is not a PNG"; exit 1; }
[ "$size" -ge 20000 ] || { echo "the screenshot looks blank"; exit 1; }
