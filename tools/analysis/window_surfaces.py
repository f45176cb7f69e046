# Which surfaces the points of each true window come from: joins a dataset's
# mapped/cloud.ply with truth/labels.bin (same order) and prints per surface label the count,
# depth behind the wall, mapped and true temperature; wall ring, strip below, quantiles, rows.
# Usage: /usr/bin/python3 window_surfaces.py DATASET (needs python3-numpy).
import json, sys, struct, numpy as np
d=sys.argv[1]
raw=open(d+'/mapped/cloud.ply','rb').read()
h=raw.index(b'end_header\n')+len(b'end_header\n')
hdr=raw[:h].decode(errors='ignore'); nv=int(hdr.split('element vertex ')[1].split()[0])
dt=np.dtype([('x','<f4'),('y','<f4'),('z','<f4'),('t','<f4'),('r','<f4'),('seen','u1'),('st','<u2')])
V=np.frombuffer(raw[h:h+nv*dt.itemsize],dtype=dt)
L=open(d+'/truth/labels.bin','rb').read()
ns=struct.unpack('<I',L[12:16])[0]; off=16; recs=[]
ldt=np.dtype([('label','u1'),('win','<i2'),('surf','<u4'),('tc','<f4')])
for s in range(ns):
    c=struct.unpack('<Q',L[off:off+8])[0]; off+=8
    recs.append(np.frombuffer(L[off:off+c*11],dtype=ldt)); off+=c*11
T=np.concatenate(recs); assert len(T)==nv,(len(T),nv)
g=json.load(open(d+'/truth/ground_truth.json'))
names={1:'wall',4:'glass',5:'frame',6:'sash',7:'clutter',8:'heater',9:'outside'}
P=np.stack([V['x'],V['y'],V['z']],1).astype(float)
for w in g['windows']:
    C=np.array(w['corners']); o=C[0]; a=C[1]-o; b=C[3]-o; W=np.linalg.norm(a); H=np.linalg.norm(b); a/=W; b/=H
    n=np.cross(a,b); 
    wall=g['walls'][w['wall']] if 'walls' in g else None
    q=P-o; u=q@a; v=q@b; dep=q@n
    # sign: depth positive away from the room (data origin = scanner)
    if (-o)@n>0: dep=-dep
    m=(u>=0)&(u<=W)&(v>=0)&(v<=H)&(dep>-0.05)&(dep<0.35)&np.isfinite(V['t'])
    print(w['id'],w['state'],'open',w['opening'],'sev',w['leak_severity'],'pts',m.sum())
    for lab in np.unique(T['label'][m]):
        k=m&(T['label']==lab); tt=V['t'][k]; tr=T['tc'][k]
        print('  %-8s n=%6d depth %.2f..%.2f  mapped T %.2f±%.2f [%.1f,%.1f]  true T %.2f±%.2f'%(names.get(lab,lab),k.sum(),np.quantile(dep[k],.05),np.quantile(dep[k],.95),tt.mean(),tt.std(),tt.min(),tt.max(),tr.mean(),tr.std()))
    # wall around
    k=(T['label']==1)&np.isfinite(V['t']); print('  all wall T median %.2f'%np.median(V['t'][k]))
    # below window on wall
    k2=(u>=0)&(u<=W)&(v>-0.5)&(v<0)&(np.abs(dep)<0.05)&np.isfinite(V['t'])
    if k2.sum(): print('  wall below window T %.2f±%.2f n=%d'%(V['t'][k2].mean(),V['t'][k2].std(),k2.sum()))
    tt=V['t'][m]; q=np.quantile(tt,[0.005,0.01,0.02,0.05,0.1,0.25,0.5,0.75,0.95])
    print('  quantiles', np.round(q,2))
    # edge band vs centre
    e=np.minimum(np.minimum(u,W-u),np.minimum(v,H-v))
    ce=m&(e>0.15); ed=m&(e<0.08)
    print('  centre %.2f (sd %.2f) edge %.2f (sd %.2f)'%(np.median(V['t'][ce]),V['t'][ce].std(),np.median(V['t'][ed]),V['t'][ed].std()))
    # rows
    for lo in np.arange(0,1,0.2):
        k=m&(v>=lo*H)&(v<(lo+0.2)*H)
        if k.sum(): print('   row %.1f %.2f sd %.2f'%(lo,np.median(V['t'][k]),V['t'][k].std()),end=';')
    print()
