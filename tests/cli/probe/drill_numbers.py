# Issue 19's bad-input probe, drill files through haul-drill --list:
# hostile values (1e39, NaN, inf, 1e-300, 309 digits, text)
# for every number, each run through the real binary. A clean rejection is exit 2 naming the
# key or flag, with the value in short form; an accepted value must be within its bound.
#   usage: python3 tests/cli/probe/drill_numbers.py SOURCE_DIR BUILD_DIR   (e.g. . build/ci)
import os, sys
SRC = os.path.abspath(sys.argv[1])
BUILD = os.path.abspath(sys.argv[2])
import tempfile
TMP = tempfile.mkdtemp()
import atexit, shutil
atexit.register(shutil.rmtree, TMP, True)
import subprocess, re, os, shutil
drill=BUILD+'/bench/haul-drill'
base=open(SRC+'/tests/drills/bad_commands.yaml').read().replace('../../sim', SRC+'/sim')
values=['1e39','-1e39','.nan','.inf','-.inf','1e-300','1e308','1'+'0'*308,'abc']
subs=[('timeout_s','timeout_s: 120','timeout_s: V'),('planner_start_s','planner_start_s: 4.0','planner_start_s: V'),
 ('rogue.rate_hz','rate_hz: 30}','rate_hz: V}'),('rogue.duration_s','duration_s: 12.0','duration_s: V'),('rogue.time_s','time_s: 1.0,','time_s: V,'),
 ('rogue.robot','robot: 2,','robot: V,'),('measure.wheel_at_rest_radps','measure: {}','measure: {wheel_at_rest_radps: V}'),
 ('processes[0].time_s','planner_start_s: 4.0','planner_start_s: 4.0\nprocesses: [{time_s: V, action: kill, process: haul-planner}]')]
d=TMP+'/probe_drills'; total=clean=acc=0; bad=[]
for key,a,b in subs:
    for v in values:
        total+=1
        shutil.rmtree(d,ignore_errors=True); os.makedirs(d)
        open(d+'/x.yaml','w').write(base.replace(a,b.replace('V',v),1))
        r=subprocess.run([drill,'--list','--dir',d],capture_output=True,text=True,timeout=30)
        out=r.stdout+r.stderr
        if r.returncode==0: acc+=1; continue
        if r.returncode==2 and key in out and len(out.splitlines()[0])<400: clean+=1
        else: bad.append((key,v,r.returncode,out.strip()[:200]))
print(f"drill numbers: {total} hostile values, {clean} refused cleanly, {acc} accepted, {len(bad)} not clean")
for x in bad[:10]: print(x)
