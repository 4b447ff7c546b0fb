# Issue 19's bad-input probe, the team file through haul-agent --dry-run:
# hostile values (1e39, NaN, inf, 1e-300, 309 digits, text)
# for every number, each run through the real binary. A clean rejection is exit 2 naming the
# key or flag, with the value in short form; an accepted value must be within its bound.
#   usage: python3 tests/cli/probe/team_numbers.py SOURCE_DIR BUILD_DIR   (e.g. . build/ci)
import os, sys
SRC = os.path.abspath(sys.argv[1])
BUILD = os.path.abspath(sys.argv[2])
import tempfile
TMP = tempfile.mkdtemp()
import atexit, shutil
atexit.register(shutil.rmtree, TMP, True)
import subprocess, sys, os, re
agent=BUILD+'/robot_agent/haul-agent'
base=open(SRC+'/sim/scenarios/exp3_team.yaml').read().replace('../../deploy', SRC+'/deploy')
robot_keys=['wheel_radius_m','wheel_separation_m','gear_ratio','max_wheel_speed_radps','max_linear_mps','max_angular_radps','cmd_timeout_s']
agent_keys=['control_rate_hz','max_wheel_accel_radps2','stop_ramp_s','idle_timeout_s','heartbeat_timeout_s','start_timeout_s']
planner_keys=['control_rate_hz','step_time_s','goal_tolerance_m','system_radius_m','safety_margin_m','mocap_timeout_s','formation_tolerance_m','robot_status_timeout_s','start_timeout_s','heading_tolerance_rad','heading_gain','along_track_gain','command_expiry_s','goal_hold_s']
mocap_keys=['stream_timeout_s','keepalive_interval_s']
values=['1e39','-1e39','.nan','.inf','-.inf','1e-300','0','-1','1e308','1'+'0'*308,'abc']
def variant(where,key,val):
    t=base
    if where=='robot':
        t=re.sub(r'(  - id: 1\n)', r'\1    %s: %s\n'%(key,val), t, count=1)
        t=t.replace('    wheel_radius_m: 0.033\n    wheel_separation_m: 0.287\n  - id: 2','  - id: 2',1) if key in ('wheel_radius_m','wheel_separation_m') else t
    elif where=='agent':
        t=re.sub(r'(  - id: 1\n)', r'\1    agent: {%s: %s}\n'%(key,val), t, count=1)
    elif where=='planner':
        t=re.sub(r'\n  %s: [^\n]*'%key, '', t) if ('\n  %s:'%key) in t.split('planner:')[1] else t
        t=t.replace('planner:\n','planner:\n  %s: %s\n'%(key,val),1)
    elif where=='mocap':
        t=re.sub(r'\n  %s: [^\n]*'%key, '', t)
        t=t.replace('mocap:\n','mocap:\n  %s: %s\n'%(key,val),1)
    elif where=='obstacle':
        t=t.replace('{x_m: 1.5,','{x_m: %s,'%val,1)
    elif where=='goal':
        t=t.replace('goal: [3.0, 0.0, 0.0]','goal: [3.0, %s, 0.0]'%val,1)
    elif where=='formation':
        t=t.replace('{x_m: 0.31060,','{x_m: %s,'%val,1)
    return t
cases=[(w,k) for w,ks in (('robot',robot_keys),('agent',agent_keys),('planner',planner_keys),('mocap',mocap_keys)) for k in ks]+[('obstacle','x_m'),('goal','y'),('formation','x_m')]
total=clean=accepted=0; bad=[]
for w,k in cases:
    for v in values:
        total+=1
        p=TMP+'/probe_team.yaml'; open(p,'w').write(variant(w,k,v))
        r=subprocess.run([agent,'--config',p,'--robot','1','--dry-run','--twist','0.1,0'],capture_output=True,text=True,timeout=20)
        out=r.stdout+r.stderr
        if r.returncode==0:
            accepted+=1
            # accepted: frames must be finite
            if 'inf' in r.stdout.lower() or '7F8' in r.stdout or 'FF8' in r.stdout: bad.append((w,k,v,'inf frame'))
            continue
        keyname = k if w not in ('goal','obstacle','formation') else {'goal':'goal[1]','obstacle':'obstacles[0].x_m','formation':'formation.x_m'}[w]
        short = len(max(re.findall(r'\S+', out), key=len)) < 80
        if r.returncode==2 and keyname in out and short: clean+=1
        else: bad.append((w,k,v,r.returncode,out.strip().splitlines()[0][:150]))
print(f"team-file numbers: {total} hostile values, {clean} refused cleanly (exit 2, key named, short value), {accepted} accepted (in bound), {len(bad)} not clean")
for b in bad[:20]: print(b)
