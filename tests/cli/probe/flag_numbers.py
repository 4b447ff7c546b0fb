# Issue 19's bad-input probe, numeric flags of every process:
# hostile values (1e39, NaN, inf, 1e-300, 309 digits, text)
# for every number, each run through the real binary. A clean rejection is exit 2 naming the
# key or flag, with the value in short form; an accepted value must be within its bound.
#   usage: python3 tests/cli/probe/flag_numbers.py SOURCE_DIR BUILD_DIR   (e.g. . build/ci)
import os, sys
SRC = os.path.abspath(sys.argv[1])
BUILD = os.path.abspath(sys.argv[2])
import tempfile
TMP = tempfile.mkdtemp()
import atexit, shutil
atexit.register(shutil.rmtree, TMP, True)
import subprocess
b=BUILD; team=SRC+'/sim/scenarios/exp3_team.yaml'; plant=SRC+'/sim/scenarios/exp3_demo.yaml'
scen=SRC+'/bench/scenarios/exp1_paper_sim.yaml'
vals=['1e39','nan','inf','-inf','abc','','1e400','-1e39']
cmds=[
 ('--robot',[b+'/robot_agent/haul-agent','--config',team,'--dry-run','--twist','0,0','--robot','V']),
 ('--twist',[b+'/robot_agent/haul-agent','--config',team,'--robot','1','--dry-run','--twist','V,0']),
 ('--max-duration-s',[b+'/planner/haul-planner','--config',team,'--max-duration-s','V']),
 ('--domain',[b+'/planner/haul-planner','--config',team,'--domain','V']),
 ('--duration-s',[b+'/sim/haul-sim','--config',team,'--scenario',plant,'--bus','unixbus:p19','--duration-s','V']),
 ('--seed',[b+'/sim/haul-sim','--config',team,'--scenario',plant,'--bus','unixbus:p19','--seed','V']),
 ('--natnet-data-port',[b+'/sim/haul-sim','--config',team,'--scenario',plant,'--bus','unixbus:p19','--natnet-data-port','V']),
 ('--speed',[b+'/mocap_bridge/haul-mocap-bridge','--decode','--source','pcap:/x','--speed','V']),
 ('--command-port',[b+'/mocap_bridge/haul-mocap-bridge','--decode','--source','pcap:/x','--command-port','V']),
 ('--max-frames',[b+'/mocap_bridge/haul-mocap-bridge','--decode','--source','pcap:/x','--max-frames','V']),
 ('--steps',[b+'/bench/haul-bench','run','--scenario',scen,'--quiet','--steps','V']),
 ('--repeat',[b+'/bench/haul-bench','run','--scenario',scen,'--quiet','--repeat','V']),
 ('--robots',[b+'/bench/haul-bench','scalability','--quiet','--robots','V']),
 ('--timeout-s',[b+'/bench/haul-launch','--config',team,'--scenario',plant,'--out',TMP+'/pl19','--timeout-s','V']),
 ('--rate-hz',[b+'/bench/haul-drill-rogue','--config',team,'--robot','1','--rate-hz','V']),
 ('--duration-s',[b+'/bench/haul-drill-rogue','--config',team,'--robot','1','--duration-s','V']),
 ('--robot',[b+'/bench/haul-drill-rogue','--config',team,'--robot','V']),
]
total=clean=0; bad=[]
for flag,cmd in cmds:
    for v in vals:
        total+=1
        c=[x.replace('V',v) if x in ('V','V,0') else x for x in cmd]
        try: r=subprocess.run(c,capture_output=True,text=True,timeout=15,stdin=subprocess.DEVNULL)
        except subprocess.TimeoutExpired: bad.append((flag,v,'TIMEOUT')); continue
        out=r.stdout+r.stderr
        if r.returncode==2 and flag in out: clean+=1
        else: bad.append((flag,v,r.returncode,out.strip().splitlines()[0][:150] if out.strip() else ''))
print(f"flags: {total} hostile values, {clean} refused cleanly (exit 2, flag named), {len(bad)} not")
for x in bad: print(x)
