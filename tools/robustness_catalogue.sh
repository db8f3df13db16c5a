#!/usr/bin/env bash
# Robustness catalogue (issue 18): bad inputs, broken set-ups and interruptions run through
# build/rigcal on copies of test_images/ made in build/catalogue/; prints one Markdown row per
# case: exit status, the first error/warning/refusal line, and what OUTDIR holds afterwards.
# Needs tools/build.sh and the trust_* renders of the test suite (build/rendered/).
#   tools/robustness_catalogue.sh > catalogue.md
cd "$(dirname "$0")/.."; ROOT=$PWD; R=$ROOT/build/rigcal; T=$ROOT/test_images; B=$ROOT/build/rendered; W=$ROOT/build/catalogue
rm -rf $W; mkdir -p $W
copy() { rm -rf $W/$1; mkdir -p $W/$1; cp -r $T/stereo_aprilgrid/{cam0,cam1,target.yaml} $W/$1/; echo $W/$1; }
state() { local o=$1; if [ ! -e "$o" ]; then echo "no OUTDIR"; return; fi; local f=$(cd $o 2>/dev/null && ls -A | tr '\n' ' '); [ -z "$f" ] && echo "empty" || echo "$f"; }
run() { local name=$1; local out=$2; shift 2; "$@" > $W/stdout 2> $W/stderr; local rc=$?
  local line=$(grep -m1 -E "error:|no calibration written|warning:" $W/stderr | cut -c1-150)
  [ -z "$line" ] && line=$(grep -m1 "recommended:" $W/stdout | cut -c1-100)
  [ -z "$line" ] && line=$(grep -m1 "^wrote " $W/stdout | cut -c1-100)
  printf '| %s | %s | %s | %s |\n' "$name" "$rc" "${line//|/\\|}" "$(state $out)"; }
echo "| case | exit | first line | OUTDIR afterwards |"; echo "|---|---|---|---|"
run "well-posed stereo (reference)" $W/o0 $R calibrate $T/stereo_aprilgrid --out $W/o0
run "missing dataset folder" $W/o1 $R calibrate $W/nope --out $W/o1
d=$(copy empty); rm $d/cam1/*; run "empty camera folder" $W/o2 $R calibrate $d --out $W/o2
d=$(copy zero); : > $d/cam0/1403709385100000000.png; run "zero-byte image" $W/o3 $R calibrate $d --out $W/o3
d=$(copy trunc); head -c 20000 $T/stereo_aprilgrid/cam0/1403709385100000000.png > $d/cam0/1403709385100000000.png; run "truncated PNG" $W/o4 $R calibrate $d --out $W/o4
d=$(copy text); echo hello > $d/cam0/1403709385100000000.png; run "text file named .png" $W/o5 $R calibrate $d --out $W/o5
d=$(copy nocam); rm -rf $d/cam0/*; for f in $d/cam1/*; do echo x > /dev/null; done; run "all images of cam0 removed" $W/o6 $R calibrate $d --out $W/o6
d=$(copy negsize); sed -i 's/tagSize: .*/tagSize: -0.088/' $d/target.yaml; run "negative tagSize" $W/o7 $R calibrate $d --out $W/o7
d=$(copy yaml); echo "tagCols: [6" >> $d/target.yaml; run "YAML syntax error" $W/o8 $R calibrate $d --out $W/o8
d=$(copy key); echo "tagColz: 6" >> $d/target.yaml; run "unknown key in target.yaml" $W/o9 $R calibrate $d --out $W/o9
d=$(copy mm); sed -i 's/tagSize: .*/tagSize: 88/' $d/target.yaml; run "tagSize 88 (millimetres)" $W/o10 $R calibrate $d --out $W/o10
d=$(copy tiny); sed -i 's/tagSize: .*/tagSize: 1e-9/' $d/target.yaml; run "tagSize 1e-9" $W/o11 $R calibrate $d --out $W/o11
d=$(copy tiny2); sed -i 's/tagSize: .*/tagSize: 1e-20/' $d/target.yaml; run "tagSize 1e-20" $W/o12 $R calibrate $d --out $W/o12
d=$(copy sp10); sed -i 's/tagSpacing: .*/tagSpacing: 10/' $d/target.yaml; run "tagSpacing 10" $W/o13 $R calibrate $d --out $W/o13
d=$(copy sp300); sed -i 's/tagSpacing: .*/tagSpacing: 1e300/' $d/target.yaml; run "tagSpacing 1e300" $W/o14 $R calibrate $d --out $W/o14
d=$(copy checker); printf "target_type: 'checkerboard'\ntargetCols: 8\ntargetRows: 6\nrowSpacingMeters: 0.04\ncolSpacingMeters: 0.04\n" > $d/target.yaml; run "checkerboard target on AprilGrid images" $W/o15 $R calibrate $d --out $W/o15
sed 's/resolution: \[752, 480\]/resolution: [640, 480]/' $T/stereo_aprilgrid/groundtruth/camchain.yaml > $W/res.yaml; run "camchain resolution mismatch" $W/o16 $R calibrate $T/stereo_aprilgrid --intrinsics $W/res.yaml --out $W/o16
python3 -c "
t=open('$T/stereo_aprilgrid/groundtruth/camchain.yaml').read(); print(t[:t.index('cam1:')])" > $W/one.yaml; run "camchain with one camera for two" $W/o17 $R calibrate $T/stereo_aprilgrid --intrinsics $W/one.yaml --out $W/o17
$R detect $T/stereo_aprilgrid --out $W/obs >/dev/null 2>&1
ob() { rm -rf $W/$1; cp -r $W/obs $W/$1; echo $W/$1; }
o=$(ob nan); sed -i '6s/,[0-9.]*,\([0-9.]*\),0,/,nan,\1,0,/' $o/cam1.csv; run "observation CSV with nan" $W/o18 $R calibrate --observations $o --target $T/stereo_aprilgrid/target.yaml --out $W/o18
o=$(ob nosize); sed -i '/image_size/d' $o/cam0.csv; run "CSV without image_size" $W/o19 $R calibrate --observations $o --target $T/stereo_aprilgrid/target.yaml --out $W/o19
run "CSV without image_size, --intrinsics given" $W/o20 $R calibrate --observations $o --target $T/stereo_aprilgrid/target.yaml --intrinsics $T/stereo_aprilgrid/groundtruth/camchain.yaml --out $W/o20
o=$(ob u300); awk -F, 'BEGIN{OFS=","} NR==10{$4="1e300"} {print}' $W/obs/cam1.csv > $o/cam1.csv; run "CSV row with u = 1e300" $W/o21 $R calibrate --observations $o --target $T/stereo_aprilgrid/target.yaml --out $W/o21
o=$(ob zero); awk -F, 'BEGIN{OFS=","} /^[0-9]/{$6=0;$7=0;$8=0} {print}' $W/obs/cam0.csv > $o/cam0.csv; run "CSV with all board coordinates 0" $W/o22 $R calibrate --observations $o --target $T/stereo_aprilgrid/target.yaml --out $W/o22
o=$(ob x123); awk -F, 'BEGIN{OFS=","} NR==20{$6=123} {print}' $W/obs/cam0.csv > $o/cam0.csv; run "CSV row with x = 123 m" $W/o23 $R calibrate --observations $o --target $T/stereo_aprilgrid/target.yaml --out $W/o23
o=$(ob dup); sed -n '10p' $W/obs/cam0.csv >> $o/cam0.csv; run "CSV with a repeated corner" $W/o24 $R calibrate --observations $o --target $T/stereo_aprilgrid/target.yaml --out $W/o24
o=$(ob big); python3 -c "
import sys
out=open('$o/cam0.csv','w'); out.write('# image_size: 752 480\nframe,board,corner_id,u,v,x,y,z,sigma_px\n')
for i in range(1000000): out.write('1,0,%d,10.5,20.5,0.1,0.2,0,0.05\n'%i)"; run "CSV with 1e6 rows in one frame" $W/o25 timeout 120 $R calibrate --observations $o --target $T/stereo_aprilgrid/target.yaml --out $W/o25
echo x > $W/afile; run "--out is a file" $W/afile/out $R calibrate $T/stereo_aprilgrid --out $W/afile/out
d=$(copy outin); run "--out is the dataset folder" $d/results.json $R calibrate $d --out $d
run "--out inside cam0" $d/cam0/out $R calibrate $d --out $d/cam0/out
run "--out /dev/null" /dev/null/x $R calibrate $T/stereo_aprilgrid --out /dev/null
mkdir -p $W/locked; cat > $W/lock.py <<PY
import fcntl, os, subprocess
fd = os.open("$W/locked", os.O_RDONLY); fcntl.flock(fd, fcntl.LOCK_EX)
r = subprocess.run(["$R", "calibrate", "$T/stereo_aprilgrid", "--out", "$W/locked"], capture_output=True, text=True)
print(r.returncode); print(r.stderr.strip().splitlines()[-1][:150])
PY
python3 $W/lock.py > $W/lock.txt; printf '| OUTDIR locked by another process | %s | %s | %s |\n' "$(sed -n 1p $W/lock.txt)" "$(sed -n 2p $W/lock.txt)" "$(state $W/locked)"
$R calibrate $T/stereo_checkerboard --out $W/sig >/dev/null 2>&1
for sig in INT TERM; do $R calibrate $T/stereo_aprilgrid --out $W/sig > /dev/null 2>&1 & p=$!; sleep 0.35; kill -$sig $p; wait $p; rc=$?; printf '| SIG%s 0.35 s into a run over an earlier run'"'"'s outputs | %s | - | %s (%s) |\n' $sig $rc "$(state $W/sig)" "$(grep -q 'resolution: \[640, 480\]' $W/sig/camchain.yaml && echo "the earlier run's set, intact: camchain.yaml still 640x480" || echo "camchain.yaml is not the earlier run's")"; done
d=$(copy huge); python3 -c "
import zlib,struct
def chunk(t,d): return struct.pack('>I',len(d))+t+d+struct.pack('>I',zlib.crc32(t+d)&0xffffffff)
w=h=20000; raw=zlib.compress(b''.join(b'\x00'+b'\xc8'*w for _ in range(h)),9)
open('$d/cam0/1403709385100000000.png','wb').write(b'\x89PNG\r\n\x1a\n'+chunk(b'IHDR',struct.pack('>IIBBBBB',w,h,8,0,0,0,0))+chunk(b'IDAT',raw)+chunk(b'IEND',b''))"; run "20000x20000 PNG ($(du -k $d/cam0/1403709385100000000.png | cut -f1) KB)" $W/o30 $R calibrate $d --out $W/o30
d=$(copy loop); ln -s a.png $d/cam0/a.png; ln -s c.png $d/cam1/b.png; ln -s b.png $d/cam1/c.png; run "symlink loops a->a, b<->c" $W/o32 $R calibrate $d --out $W/o32
d=$(copy dangling); ln -s nowhere.png $d/cam0/d.png; run "dangling symlink" $W/o33 $R calibrate $d --out $W/o33
run "pure translation (degenerate_translation)" $W/o34 $R calibrate $T/degenerate_translation --out $W/o34
run "same, true intrinsics given" $W/o35 $R calibrate $T/degenerate_translation --intrinsics $T/degenerate_translation/groundtruth/camchain.yaml --out $W/o35
run "two same-id prints (trust_board_copies)" $W/o36 $R calibrate $B/trust_board_copies --out $W/o36
run "moved board (trust_moved_board)" $W/o37 $R calibrate $B/trust_moved_board --out $W/o37
run "--model B on a stereo set" $W/o38 $R calibrate $T/stereo_aprilgrid --model B --out $W/o38
run "--threads -1" $W/o39 $R calibrate $T/stereo_aprilgrid --threads -1 --out $W/o39
run "--models fisheye" $W/o40 $R calibrate $T/stereo_aprilgrid --models fisheye --out $W/o40
run "--board-copies twice" $W/o41 $R calibrate $T/stereo_aprilgrid --board-copies twice --out $W/o41
run "--max-image-pixels 1000" $W/o42 $R calibrate $T/stereo_aprilgrid --max-image-pixels 1000 --out $W/o42
d=$(copy notarget); rm $d/target.yaml; run "no target.yaml" $W/o43 $R calibrate $d --out $W/o43
d=$(copy one); rm -rf $d/cam1; run "one camera only (an intrinsics calibration)" $W/o44 $R calibrate $d --out $W/o44
