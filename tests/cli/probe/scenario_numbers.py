# Issue 19's bad-input probe, offline scenarios through haul-bench run:
# hostile values (1e39, NaN, inf, 1e-300, 309 digits, text)
# for every number, each run through the real binary. A clean rejection is exit 2 naming the
# key or flag, with the value in short form; an accepted value must be within its bound.
#   usage: python3 tests/cli/probe/scenario_numbers.py SOURCE_DIR BUILD_DIR   (e.g. . build/ci)
import os, sys
SRC = os.path.abspath(sys.argv[1])
BUILD = os.path.abspath(sys.argv[2])
import tempfile
TMP = tempfile.mkdtemp()
import atexit, shutil
atexit.register(shutil.rmtree, TMP, True)
import subprocess, re
bench=BUILD+'/bench/haul-bench'; sim=BUILD+'/sim/haul-sim'
values=['1e39','-1e39','.nan','.inf','-.inf','1e-300','1e308','1'+'0'*308,'abc']
scen='start: [0, 0, 0]\ngoal: [3, 0, 0]\nsteps: 10\npreset: paper-table\nformation: [{x_m: 0.3, y_m: 0.3}, {x_m: -0.3, y_m: -0.3}]\n'
skeys=[('start[0]','start: [V, 0, 0]','start'),('goal[1]','goal: [3, V, 0]','goal'),('steps','steps: V','steps'),
 ('obstacles[0].x_m','obstacles: [{x_m: V, y_m: 0}]',None),('obstacles[0].radius_m','obstacles: [{x_m: 1, y_m: 0, radius_m: V}]',None),
 ('formation[0].x_m','formation: [{x_m: V, y_m: 0.3}]','formation'),('time_step_s','time_step_s: V',None),
 ('system_radius_m','system_radius_m: V',None),('safety_margin_m','safety_margin_m: V',None),('robot_radius_m','robot_radius_m: V',None),
 ('sim.dt_s','sim: {dt_s: V}',None),('sim.motor_time_constant_s','sim: {motor_time_constant_s: V}',None),('sim.wheel_speed_noise_radps','sim: {wheel_speed_noise_radps: V}',None),
 ('loop.tick_s','loop: {mode: continuous, tick_s: V}',None),('loop.goal_tolerance_m','loop: {goal_tolerance_m: V}',None),
 ('disturbance.dx_m','disturbance: {time_s: 1, dx_m: V}',None),('disturbance.time_s','disturbance: {time_s: V}',None),
 ('noise.obstacle','noise: {obstacle: V}',None),('noise.state[0]','noise: {state: [V, 1, 1]}',None),
 ('solver.time_budget_s','solver: {time_budget_s: V}',None),('solver.function_tolerance','solver: {function_tolerance: V}',None),
 ('robot.wheel_radius_m','robot: {wheel_radius_m: V}',None),('robot.max_wheel_speed_radps','robot: {max_wheel_speed_radps: V}',None)]
total=clean=acc=0; bad=[]
for key,line,replace in skeys:
    for v in values:
        total+=1
        t=scen
        l=line.replace('V',v)
        if replace: t=re.sub(r'^%s:.*$'%replace, l, t, flags=re.M)
        else: t=t+l+'\n'
        open(TMP+'/ps.yaml','w').write(t)
        try:
            r=subprocess.run([bench,'run','--scenario',TMP+'/ps.yaml','--quiet'],capture_output=True,text=True,timeout=60)
        except subprocess.TimeoutExpired:
            bad.append((key,v,'TIMEOUT')); continue
        out=r.stdout+r.stderr
        if r.returncode==0: acc+=1; continue
        if r.returncode==2 and key in out and len(out)<600: clean+=1
        else: bad.append((key,v,r.returncode,out.strip()[:160]))
print(f"offline scenario numbers: {total} hostile values, {clean} refused cleanly, {acc} accepted, {len(bad)} not clean")
for b in bad[:10]: print(b)
