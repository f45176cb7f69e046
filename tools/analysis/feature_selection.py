# Feature check for the label model: a naive-Bayes Student-t model per
# label over (a, b) of the 64 samples and the context features of thermo fit's windows_*.json.
#  1. separation of each feature closed vs damaged and open vs closed on the TRAINING windows
#     (AUC, 0.5 = none);
#  2. greedy forward selection on the training windows by 5-fold cross-validated log loss
#     (folds by room, so a room's windows are never on both sides), stopping when no feature
#     lowers it by more than 0.005; the open label optionally a two-component mixture split by
#     the sign of vertical_tilt (--mixture), like LogStatFitOptions::fit_open_mixture;
#  3. with TEST.json, the chosen subset evaluated once on the test windows.
# Usage: /usr/bin/python3 feature_selection.py TRAIN.json [DEV.json] [--mixture]
# (needs python3-numpy).
import json, sys
import numpy as np

NAMES = ['a', 'b', 'coldness', 'below_cooling', 'vertical_tilt', 'edge_contrast', 'fill',
         'cold_tail', 'fine_roughness', 'edge_cold_max', 'edge_cold_range', 'edge_streak',
         'edge_fine_roughness', 'edge_cold_fraction', 'sash_lean', 'glass_edge_drop',
         'glass_dip_fraction', 'glass_streak']
L = {'closed': 0, 'open': 1, 'damaged': 2}
TILT = NAMES.index('vertical_tilt')


def knn_rough(P, t, K=4):
    D = ((P[:, None, :] - P[None, :, :]) ** 2).sum(-1)
    np.fill_diagonal(D, np.inf)
    idx = np.argsort(D, axis=1)[:, :K]
    return np.abs(t[:, None] - t[idx]).mean(1)


def load(f):
    X, y, rooms = [], [], []
    for w in json.load(open(f))['windows']:
        P = np.array(w['points'], float)
        t = np.array([np.nan if x is None else x for x in w['t']], float)
        ok = np.isfinite(t)
        if ok.sum() < 5:  # no evidence (the fit skips these windows too)
            continue
        P, t = P[ok], t[ok]
        sign, scale = w.get('frame', [1.0, 1.0])  # the room's frame (core/label_context.h)
        t = sign * t / scale
        v = t.var()
        r = knn_rough(P, t).mean()
        a = np.log(v + 1e-4)
        b = np.log(r + 1e-2) - 0.5 * a
        c = [np.nan if x is None else x for x in w['context']]
        X.append([a, b] + c)
        y.append(L[w['label']])
        rooms.append(w['id'].split('/')[0])
    return np.array(X), np.array(y), rooms


def t_logpdf(x, m, s, nu=2.0):
    z = (x - m) / s
    return -0.5 * nu * np.log1p(z * z / nu) - np.log(s)


def moments(X):
    return np.nanmean(X, 0), np.maximum(np.nanstd(X, 0), 0.05)


def nb_fit(X, y, mixture):
    P = []
    for l in range(3):
        Xl = X[y == l]
        if l == 1 and mixture:
            tilt = Xl[:, TILT]
            parts = [Xl[~(tilt < 0)], Xl[tilt < 0]]
            if min(len(p) for p in parts) >= 2:
                P.append([(moments(p), len(p) / len(Xl)) for p in parts])
                continue
        P.append([(moments(Xl), 1.0)])
    return P


def nb_pred(P, X, use):
    S = np.zeros((len(X), 3))
    for l, comps in enumerate(P):
        cs = []
        for (m, s), w in comps:
            lp = t_logpdf(X, m, s)
            lp[np.isnan(lp)] = 0
            cs.append(np.log(w) + lp[:, use].sum(1))
        cs = np.array(cs)
        top = cs.max(0)
        S[:, l] = top + np.log(np.exp(cs - top).sum(0))
    S -= S.max(1, keepdims=True)
    p = np.exp(S)
    p /= p.sum(1, keepdims=True)
    return p


def scores(p, y):
    ll = -np.log(np.maximum(p[np.arange(len(y)), y], 1e-300)).mean()
    return ll, (p.argmax(1) == y).mean()


def auc(a, b):
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if len(a) == 0 or len(b) == 0:
        return float('nan')
    return ((a[:, None] > b[None, :]).mean() + 0.5 * (a[:, None] == b[None, :]).mean())


def cv_loss(X, y, rooms, use, mixture, folds=5):
    names = sorted(set(rooms))
    fold_of = {r: i % folds for i, r in enumerate(names)}
    f = np.array([fold_of[r] for r in rooms])
    p = np.zeros((len(y), 3))
    for k in range(folds):
        P = nb_fit(X[f != k], y[f != k], mixture)
        p[f == k] = nb_pred(P, X[f == k], use)
    return scores(p, y)


args = [a for a in sys.argv[1:] if not a.startswith('--')]
mixture = '--mixture' in sys.argv
Xtr, ytr, rtr = load(args[0])
print('train windows', len(ytr), 'per label', np.bincount(ytr).tolist(), 'mixture', mixture)
print('feature separation on train (AUC; 0.5 none): closed vs damaged, closed vs open')
for k, name in enumerate(NAMES[:Xtr.shape[1]]):
    print('  %-20s %.3f %.3f' % (name, auc(Xtr[ytr == 2, k], Xtr[ytr == 0, k]),
                                 auc(Xtr[ytr == 1, k], Xtr[ytr == 0, k])))
sel, rest = [0, 1], list(range(2, Xtr.shape[1]))
best_ll, best_acc = cv_loss(Xtr, ytr, rtr, sel, mixture)
print('start a, b: cv log loss %.3f acc %.3f' % (best_ll, best_acc))
while rest:
    trial = [(cv_loss(Xtr, ytr, rtr, sel + [k], mixture), k) for k in rest]
    (ll, acc), k = min(trial)
    if ll > best_ll - 0.005:
        break
    sel.append(k)
    rest.remove(k)
    best_ll, best_acc = ll, acc
    print('add %-20s cv log loss %.3f acc %.3f' % (NAMES[k], ll, acc))
print('selected:', [NAMES[k] for k in sel])
if len(args) > 1:
    Xte, yte, _ = load(args[1])
    P = nb_fit(Xtr, ytr, mixture)
    for name, use in [('selected', sel), ('all', list(range(Xtr.shape[1])))]:
        p = nb_pred(P, Xte, use)
        ll, acc = scores(p, yte)
        C = np.zeros((3, 3), int)
        for a_, b_ in zip(yte, p.argmax(1)):
            C[a_, b_] += 1
        print('test %-8s acc %.3f ll %.3f confusion %s' % (name, acc, ll, C.tolist()))
