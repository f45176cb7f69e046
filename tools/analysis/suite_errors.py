# Misclassified matched windows of a suite run with their context features (an
# error study on the dev suite; never on test or shifted suites). Usage: /usr/bin/python3 tools/analysis/suite_errors.py SUITE_OUT_DIR \
#     FIT_OUT_DIR/windows_test.json   (needs python3-numpy)
import json, glob, sys
import numpy as np
names=['coldness','below_cooling','vertical_tilt','edge_contrast','fill','cold_tail','fine_roughness','edge_cold_max','edge_cold_range','edge_streak','edge_fine_roughness','edge_cold_fraction','sash_lean',
       'glass_edge_drop','glass_dip_fraction','glass_streak']
feat={w['id']:(w['label'],w['context'],len([t for t in w['t'] if t is not None])) for w in json.load(open(sys.argv[2]))['windows']}
L={'closed':0,'open':1,'tilted':1,'damaged':2}
C=np.zeros((3,3),int); unl=0
for f in sorted(glob.glob(sys.argv[1]+'/rooms/*.json')):
    j=json.load(open(f))
    room=j.get('room') or j.get('score',{}).get('room')
    sc=j['score'] if 'score' in j else j
    for o in sc['windows']['outcomes']:
        if not o['matched']: continue
        if not o.get('labelled',True): unl+=1; print('UNLABELLED',room,o['id'],o['state']); continue
        t=L[o['state']]; p=L[o['predicted']]; C[t,p]+=1
        if t!=p:
            k=room+'/'+o['id']; fe=feat.get(k)
            s=' '.join('%s=%s'%(names[i], 'nan' if fe is None or fe[1][i] is None else '%.2f'%fe[1][i]) for i in [2,12,4,8,9,10,6,14] if i < len(fe[1])) if fe else 'no-fit-window'
            print(k,o['state'],'->',o['predicted'],'ll=%.2f'%o['log_loss'],s)
print(C, 'unlabelled',unl, 'acc', np.trace(C)/(C.sum()+unl))
