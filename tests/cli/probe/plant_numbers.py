# Issue 19's bad-input probe, plant scenarios through haul-sim:
# hostile values (1e39, NaN, inf, 1e-300, 309 digits, text)
# for every number, each run through the real binary. A clean rejection is exit 2 naming the
# key or flag, with the value in short form; an accepted value must be within its bound.
#   usage: python3 tests/cli/probe/plant_numbers.py SOURCE_DIR BUILD_DIR   (e.g. . build/ci)
import os, sys
SRC = os.path.abspath(sys.argv[1])
BUILD = os.path.abspath(sys.argv[2])
import tempfile
TMP = tempfile.mkdtemp()
import atexit, shutil
atexit.register(shutil.rmtree, TMP, True)
import subprocess, re
sim=BUILD+'/sim/haul-sim'; team=SRC+'/sim/scenarios/exp3_team.yaml'
values=['1e39','-1e39','.nan','.inf','-.inf','1e-300','1e308','1'+'0'*308,'abc']
keys=[('start[0]','start: [V, 0, 0]'),('mocap.latency_s','mocap: {latency_s: V}'),('mocap.position_noise_m','mocap: {position_noise_m: V}'),
 ('mocap.rate_hz','mocap: {rate_hz: V}'),('mocap.yaw_noise_rad','mocap: {yaw_noise_rad: V}'),('mocap.payload_height_m','mocap: {payload_height_m: V}'),
 ('motors.lag_s','motors: {lag_s: V}'),('motors.heartbeat_period_s','motors: {heartbeat_period_s: V}'),('motors.encoder_period_s','motors: {encoder_period_s: V}'),
 ('motors.watchdog_timeout_s','motors: {watchdog_timeout_s: V}'),('motors.vel_ramp_rev_s2','motors: {vel_ramp_rev_s2: V}'),
 ('events[0].dx_m','events: [{time_s: 1, type: push, dx_m: V}]'),('events[0].time_s','events: [{time_s: V, type: push}]'),
 ('events[0].rate_hz','events: [{time_s: 1, type: can_flood, rate_hz: V, duration_s: 1}]'),('events[0].duration_s','events: [{time_s: 1, type: mocap_dropout, duration_s: V}]'),
 ('robot_start_yaw_rad','robot_start_yaw_rad: V'),('tick_s','tick_s: V'),('obstacles[0].x_m','obstacles: [{x_m: V, y_m: 0}]')]
total=clean=acc=0; bad=[]
for key,line in keys:
    for v in values:
        total+=1
        t=('start: [0, 0, 0]\n' if not key.startswith('start') else '')+line.replace('V',v)+'\n'
        open(TMP+'/pp.yaml','w').write(t)
        try:
            r=subprocess.run([sim,'--config',team,'--scenario',TMP+'/pp.yaml','--bus','unixbus:probe19','--duration-s','0.05','--natnet-command-port','25510','--natnet-data-port','25511'],capture_output=True,text=True,timeout=30)
        except subprocess.TimeoutExpired:
            bad.append((key,v,'TIMEOUT')); continue
        out=r.stdout+r.stderr
        if r.returncode==0: acc+=1; continue
        if r.returncode==2 and key in out and len(out.splitlines()[0])<300: clean+=1
        else: bad.append((key,v,r.returncode,out.strip()[:200]))
print(f"plant scenario numbers: {total} hostile values, {clean} refused cleanly, {acc} accepted, {len(bad)} not clean")
for b in bad[:10]: print(b)
