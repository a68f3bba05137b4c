import json,sys,glob
for f in sys.argv[1:]:
    try: d=json.load(open(f))
    except Exception as e: print(f, 'FAILED'); continue
    s=d['spins']
    print(f.split('/')[-1], d['nodes'], 'wall %.1f'%d['wall_s'], 'spin1 %.2f'%d.get('spin1_wall',0), 'spins2-10 %.2f'%d.get('wall_per_spin_2_10',0), 'steps',d['steps'], 'newton',sum(x['newton'] for x in s), 'jac',sum(x['jac'] for x in s),'sw',sum(x['switches'] for x in s), 'pn_s %.1f'%d['stats']['pn_time'], 'fb1',d['stats']['flipback1'],'fb10',d['stats']['flipback10'], 'comavg', ' '.join('%.3f'%x['com_offset_mean'] for x in d['slow']))
