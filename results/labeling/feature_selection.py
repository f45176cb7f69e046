# Feature check for the label model (session 3, issue 8): a naive-Bayes Student-t model per label
# over (a, b) of the 64 samples and the context features of thermo fit's windows_*.json; accuracy
# per feature subset and a greedy forward selection on the training windows (in-sample log loss).
# Usage: /usr/bin/python3 feature_selection.py TRAIN.json [TEST.json] (needs python3-numpy).
import json,sys,numpy as np
def knn_rough(P,t,K=4):
    D=((P[:,None,:]-P[None,:,:])**2).sum(-1); np.fill_diagonal(D,np.inf)
    idx=np.argsort(D,axis=1)[:,:K]
    return np.abs(t[:,None]-t[idx]).mean(1)
L={'closed':0,'open':1,'damaged':2}
def load(f):
    X=[];y=[];ids=[]
    for w in json.load(open(f))['windows']:
        P=np.array(w['points'],float); t=np.array([np.nan if x is None else x for x in w['t']],float)
        ok=np.isfinite(t); P=P[ok]; t=t[ok]
        v=t.var(); r=knn_rough(P,t).mean()
        a=np.log(v+1e-4); b=np.log(r+1e-2)-0.5*a
        c=[np.nan if x is None else x for x in w['context']]
        X.append([a,b]+c); y.append(L[w['label']]); ids.append(w['id'])
    return np.array(X),np.array(y),ids
def t_logpdf(x,m,s,nu=2.0):
    z=(x-m)/s; return -0.5*nu*np.log1p(z*z/nu)-np.log(s)
def nb_fit(X,y):
    P=[]
    for l in range(3):
        Xl=X[y==l]; m=np.nanmean(Xl,0); s=np.maximum(np.nanstd(Xl,0),0.05); P.append((m,s))
    return P
def nb_pred(P,X,use):
    S=np.zeros((len(X),3))
    for l,(m,s) in enumerate(P):
        lp=t_logpdf(X,m,s); lp[np.isnan(lp)]=0; S[:,l]=lp[:,use].sum(1)
    S-=S.max(1,keepdims=True); p=np.exp(S); p/=p.sum(1,keepdims=True); return p
Xtr,ytr,_=load(sys.argv[1]); 
Xte,yte,ids=load(sys.argv[2]) if len(sys.argv)>2 else (Xtr,ytr,None)
names=['a','b']+['cold','below','vtilt','edge','fill','tail','fine'][:Xtr.shape[1]-2]
P=nb_fit(Xtr,ytr)
for use in [[0,1],list(range(Xtr.shape[1]))]+[[0,1,k] for k in range(2,Xtr.shape[1])]:
    p=nb_pred(P,Xte,use); pred=p.argmax(1)
    acc=(pred==yte).mean(); ll=-np.log(np.maximum(p[np.arange(len(yte)),yte],1e-300)).mean()
    C=np.zeros((3,3),int)
    for a_,b_ in zip(yte,pred): C[a_,b_]+=1
    print([names[k] for k in use],'acc %.3f ll %.3f'%(acc,ll),C.tolist())
# greedy forward selection on train (in-sample log loss)
sel=[0,1]; rest=list(range(2,Xtr.shape[1]))
while rest:
    best=None
    for k in rest:
        p=nb_pred(P,Xtr,sel+[k]); ll=-np.log(np.maximum(p[np.arange(len(ytr)),ytr],1e-300)).mean(); acc=(p.argmax(1)==ytr).mean()
        if best is None or ll<best[0]: best=(ll,k,acc)
    sel.append(best[1]); rest.remove(best[1]); print('add',names[best[1]],'train ll %.3f acc %.3f'%(best[0],best[2]))
