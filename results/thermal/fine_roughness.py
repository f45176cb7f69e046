# Fine roughness of true windows (session 3, issue 5/8): for each dataset folder (thermo simulate),
# the mapped points inside each true rectangle on a 2/4 cm grid, |cell - median of 8 neighbours|,
# quantiles absolute and over the window spread. Needs numpy (/usr/bin/python3, python3-numpy).
import json, sys, struct, numpy as np
def load(d):
    raw=open(d+'/mapped/cloud.ply','rb').read()
    h=raw.index(b'end_header\n')+len(b'end_header\n')
    hdr=raw[:h].decode(errors='ignore'); nv=int(hdr.split('element vertex ')[1].split()[0])
    dt=np.dtype([('x','<f4'),('y','<f4'),('z','<f4'),('t','<f4'),('r','<f4'),('seen','u1'),('st','<u2')])
    V=np.frombuffer(raw[h:h+nv*dt.itemsize],dtype=dt)
    return V,json.load(open(d+'/truth/ground_truth.json'))
for d in sys.argv[1:]:
    V,g=load(d); P=np.stack([V['x'],V['y'],V['z']],1).astype(float)
    for w in g['windows']:
        C=np.array(w['corners']); o=C[0]; a=C[1]-o; b=C[3]-o; W=np.linalg.norm(a); H=np.linalg.norm(b); a/=W; b/=H
        n=np.cross(a,b); q=P-o; u=q@a; v=q@b; dep=q@n
        if (-o)@n>0: dep=-dep
        m=(u>=0)&(u<=W)&(v>=0)&(v<=H)&(dep>-0.05)&(dep<0.35)&np.isfinite(V['t'])
        for cell in [0.02,0.04]:
            iu=(u[m]/cell).astype(int); iv=(v[m]/cell).astype(int); t=V['t'][m]
            nu_,nv_=iu.max()+1,iv.max()+1
            S=np.zeros((nu_,nv_)); N=np.zeros((nu_,nv_))
            np.add.at(S,(iu,iv),t); np.add.at(N,(iu,iv),1)
            G=np.where(N>0,S/np.maximum(N,1),np.nan)
            # neighbour median of 3x3
            pad=np.pad(G,1,constant_values=np.nan)
            st=np.stack([pad[1+du:1+du+nu_,1+dv:1+dv+nv_] for du in (-1,0,1) for dv in (-1,0,1) if (du,dv)!=(0,0)],0)
            med=np.nanmedian(st,0)
            dev=np.abs(G-med); dev=dev[np.isfinite(dev)]
            tt=V['t'][m]; spread=np.quantile(tt,0.95)-np.quantile(tt,0.05)+0.3
            print(w['state'],w['leak_severity'],'cell',cell,'dev q50 %.3f q90 %.3f q99 %.3f  /spread q90 %.3f q99 %.3f'%(np.quantile(dev,.5),np.quantile(dev,.9),np.quantile(dev,.99),np.quantile(dev,.9)/spread,np.quantile(dev,.99)/spread))
