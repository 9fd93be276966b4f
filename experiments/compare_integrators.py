#!/usr/bin/python3
"""Ball in Cup: explicit against the implicit configurations, wall time per simulated second.

Runs every configuration of ROWS --reps times in interleaved order (the machine is shared and
noisy: only ratios within one run mean something) and prints docs/performance.md's table, medians,
with explicit's row of the same stiffness as the baseline.
  experiments/compare_integrators.py --binary build/experiments/softpath [--reps 3] [--out DIR]
With the Python module on PYTHONPATH (PYTHONPATH=build/python, docs/python.md) the runs are made
in this process through it; without it, or with --cli, through the binary.
"""
import argparse, json, os, pathlib, statistics, subprocess, sys
try:
    import softpath
except ImportError:
    softpath = None

here = pathlib.Path(__file__).resolve().parent
ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument('--binary', default=str(here.parent / 'build' / 'experiments' / 'softpath'))
ap.add_argument('--config', default=str(here / 'ball_in_cup.yaml'))
ap.add_argument('--reps', type=int, default=3)
ap.add_argument('--out', default='/tmp/softpath_compare_integrators', help='scratch output directory')
ap.add_argument('--match', action='append', default=[],
                help='run only the configurations whose name contains this (repeatable); explicit always runs')
ap.add_argument('--cli', action='store_true', help='run through the binary even when the Python module imports')
a = ap.parse_args()
if a.cli:
    softpath = None
B, C = a.binary, a.config
if softpath is None and not os.access(B, os.X_OK):
    print(f'error: {B}: no softpath binary (build first, or pass --binary)', file=sys.stderr)
    sys.exit(2)
if not os.path.isfile(C):
    print(f'error: {C}: no such config', file=sys.stderr)
    sys.exit(2)
rows=[
 (200,'explicit dt 0.002',['simulation.integrator=explicit','simulation.dt=0.002']),
 (200,'implicit when_needed dt 0.0025 (default)',[]),
 (200,'implicit never dt 0.0025',['simulation.refactor=never']),
 (200,'implicit never dt 0.01',['simulation.refactor=never','simulation.dt=0.01']),
 (200,'implicit never dt 0.01 penalty 10',['simulation.refactor=never','simulation.dt=0.01','contact.penalty=10']),
 (200,'implicit never dt 0.0125 penalty 10',['simulation.refactor=never','simulation.dt=0.0125','contact.penalty=10']),
 (200,'implicit never dt 0.02 penalty 10',['simulation.refactor=never','simulation.dt=0.02','contact.penalty=10']),
 (200,'implicit never dt 0.025 penalty 10',['simulation.refactor=never','simulation.dt=0.025','contact.penalty=10']),
 (200,'implicit never dt 0.03 penalty 20',['simulation.refactor=never','simulation.dt=0.03','contact.penalty=20']),
 (200,'implicit never dt 0.04 penalty 40',['simulation.refactor=never','simulation.dt=0.04','contact.penalty=40']),
 (200,'cvode CHOLMOD dt 0.0025',['simulation.integrator=cvode']),
 (200,'cvode cg dt 0.0025',['simulation.integrator=cvode','simulation.linear_solver=cg']),
 (200,'cvode KLU dt 0.0025',['simulation.integrator=cvode','simulation.linear_solver=klu']),
 (2000,'explicit dt 0.0005',['simulation.integrator=explicit','simulation.dt=0.0005']),
 (2000,'implicit when_needed dt 0.0025',[]),
 (2000,'implicit never dt 0.005',['simulation.refactor=never','simulation.dt=0.005']),
 (2000,'implicit never dt 0.005 penalty 10',['simulation.refactor=never','simulation.dt=0.005','contact.penalty=10']),
 (2000,'implicit never dt 0.0075 penalty 10',['simulation.refactor=never','simulation.dt=0.0075','contact.penalty=10']),
 (2000,'implicit never dt 0.01 penalty 10',['simulation.refactor=never','simulation.dt=0.01','contact.penalty=10']),
 (2000,'implicit never dt 0.0125 penalty 10',['simulation.refactor=never','simulation.dt=0.0125','contact.penalty=10']),
 (2000,'implicit never dt 0.015 penalty 10',['simulation.refactor=never','simulation.dt=0.015','contact.penalty=10']),
 (2000,'implicit never dt 0.025 penalty 20',['simulation.refactor=never','simulation.dt=0.025','contact.penalty=20']),
 (2000,'implicit never dt 0.03 penalty 40',['simulation.refactor=never','simulation.dt=0.03','contact.penalty=40']),
 (2000,'cvode CHOLMOD dt 0.0025',['simulation.integrator=cvode']),
 (2000,'cvode cg dt 0.0025',['simulation.integrator=cvode','simulation.linear_solver=cg']),
]
if a.match:
    rows=[r for r in rows if r[1].startswith('explicit') or any(m in r[1] for m in a.match)]
res={i:[] for i in range(len(rows))}
for rep in range(a.reps):
  for i,(k,name,sets) in enumerate(rows):
    overrides=['output.frames_every=0',f'robot.springs.stiffness={k}']+sets
    if softpath is not None:
      r=softpath.run(C,out=a.out,overrides=overrides).result
    else:
      args=[B,'run',C,'--out',a.out,'--quiet']
      for s in overrides: args+=['--set',s]
      result=os.path.join(a.out,'result.json')
      if os.path.exists(result): os.remove(result)
      proc=subprocess.run(args,stdout=subprocess.DEVNULL,stderr=subprocess.PIPE,text=True)
      if not os.path.exists(result):
        print(f'error: {name} (stiffness {k}) wrote no result.json, exit code {proc.returncode}: {proc.stderr.strip()}',
              file=sys.stderr)
        sys.exit(1)
      r=json.load(open(result))
    t=r['timing']; p=r['physics']
    res[i].append(dict(ok=r['stopped']=='goal',stopped=r['stopped'],steps=t['steps'],replans=r['path']['replans'],
      wps=t['simulation_s']/max(p['simulated_time'],1e-12),intms=1e3*t['integrator_s']/max(t['steps'],1),contms=1e3*t['contact_s']/max(t['steps'],1),
      strain=p['max_strain'],vol=p['max_volume_error'],pen=p['max_penetration']))
out=[]
for i,(k,name,sets) in enumerate(rows):
  rs=res[i]; med=lambda key: statistics.median(x[key] for x in rs)
  out.append(dict(k=k,name=name,ok=sum(x['ok'] for x in rs),n=len(rs),stopped=rs[0]['stopped'],steps=med('steps'),replans=med('replans'),wps=med('wps'),intms=med('intms'),contms=med('contms'),strain=med('strain'),vol=med('vol'),pen=med('pen')))
print('| stiffness | configuration | success | steps | replans | integrator ms/step | contact ms/step | wall / simulated s | explicit ÷ this | max strain | max volume error | max penetration |')
print('|---|---|---|---|---|---|---|---|---|---|---|---|')
best={}
for o in out:
  if o['name'].startswith('explicit') : best[o['k']]=o['wps']
for o in out:
  ratio=best[o['k']]/o['wps'] if o['ok']==o['n'] else float('nan')
  print(f"| {o['k']} | {o['name']} | {o['ok']}/{o['n']}{'' if o['ok']==o['n'] else ' ('+o['stopped']+')'} | {o['steps']:.0f} | {o['replans']:.0f} | {o['intms']:.3f} | {o['contms']:.3f} | {o['wps']:.3f} | {ratio:.2f} | {o['strain']:.2f} | {o['vol']:.3f} | {o['pen']:.4f} |")
