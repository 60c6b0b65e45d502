"""Prototype for an estimator that stays at the bound on a moving base: the gyro's I, Q fitted
by weighted least squares under a Tukey (cosine-tapered) window over the record's samples, and
the σ from the residual power at the harmonics 2…K+1 (fitted jointly under the same weights).

The rectangular window of today's fits leaks the vehicle's sway (a tone at 0.3–0.7 Hz, 20–50
bins away) into the once-per-revolution bin as 1/distance; a taper of fraction a (a/2 at each
end) makes the far leakage fall off as 1/distance³, at a white-noise cost in σ of
√(N·Σw²)/Σw (printed). Each trial is `northfinder simulate --seed <trial>`; K from the
environment (default 4).

    cargo build --release -p northfinder-cli
    python3 bench/taper.py scenarios/navigation-grade.toml 72 80               # its own sway
    python3 bench/taper.py scenarios/navigation-grade.toml 72 80 'base.motion=[]'  # still

Measured 2026-12-15 (gyro alone, a plain sine fit without the optimal method's spin removal;
σ_IQ = √((σ_I² + σ_Q²)/2) over the trials, ±8% for 80 trials, the ratios between windows of the
same trials far tighter):

| record | window | σ_IQ moving | σ_IQ still | moving/still | side-bin σ̂/σ (moving) | within 2σ̂ |
|---|---|---|---|---|---|---|
| 72 s, 80 trials | rect | 2.27e-7 | 9.98e-8 | 2.27 | 0.96 (σ_I 3.3× σ_Q) | 0.97 |
| 72 s | Tukey 0.05 | 1.25e-7 | 8.88e-8 | 1.40 | 1.01 | 0.96 |
| 72 s | Tukey 0.10 | 9.64e-8 | 9.09e-8 | 1.06 | 1.07 | 0.94 |
| 288 s, 60 trials | rect | 6.42e-8 | 5.17e-8 | 1.24 | 0.97 | 0.93 |
| 288 s | Tukey 0.05 | 5.04e-8 | 5.10e-8 | 0.99 | 1.01 | 0.93 |
| 288 s | Tukey 0.10 | 5.13e-8 | 5.18e-8 | 0.99 | 0.98 | 0.91 |

On `scenarios/paper.toml` (white noise, 72 s, 200 trials) the taper costs 1.015× (0.05) and
1.032× (0.10) in σ, as its formula says (1.0095, 1.019 in the limit), and the side-bin σ̂ is
1.00× with 94% within 2σ̂. So one fixed taper cannot both reach ≤ 1.10× on one swaying
revolution (it needs 0.10) and keep ≤ 1.03× the bound on white noise (optimal is at 1.026×
already): the taper must follow the record's evidence, or shorten with the number of
revolutions (at 288 s 0.05 is enough).
"""

import sys, math, statistics as st, subprocess, csv, os
B=os.environ.get('NORTHFINDER', os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'target', 'release', 'northfinder'))
scen,dur,trials=sys.argv[1],float(sys.argv[2]),int(sys.argv[3]); extra=sys.argv[4:]
def record(seed):
    out=f'/tmp/tp_{os.getpid()}.csv'
    subprocess.run([B,'simulate','--scenario',scen,'--seed',str(seed),'--set',f'sampling.duration_s={dur}','--out',out]+sum([['--set',e] for e in extra],[]),check=True,capture_output=True)
    rows=list(csv.reader(open(out))); head=rows[0]
    return head,[[float(v) for v in r] for r in rows[1:]]
def solve3(A,b):
    n=len(b); M=[A[i][:]+[b[i]] for i in range(n)]
    for c in range(n):
        p=max(range(c,n),key=lambda r:abs(M[r][c])); M[c],M[p]=M[p],M[c]
        for r in range(n):
            if r!=c:
                f=M[r][c]/M[c][c]
                for k in range(c,n+1): M[r][k]-=f*M[c][k]
    return [M[i][n]/M[i][i] for i in range(n)]
def tukey(u,a):
    if a==0: return 1.0
    if u<a/2: return 0.5*(1-math.cos(2*math.pi*u/a))
    if u>1-a/2: return 0.5*(1-math.cos(2*math.pi*(1-u)/a))
    return 1.0
tapers=[0.0,0.05,0.1,0.2]
K=int(os.environ.get('K','4'))
res={a:[] for a in tapers}; est={a:[] for a in tapers}
for s in range(1,trials+1):
    head,rows=record(s); incr=head[2]=='gyro_dtheta_rad'
    t=[r[0] for r in rows]; enc=[r[1] for r in rows]; g=[r[2] for r in rows]
    un=[enc[0]]
    for e in enc[1:]:
        d=e-un[-1]; d-=2*math.pi*round(d/(2*math.pi)); un.append(un[-1]+d)
    if incr:
        dt=t[1]-t[0]; al=[(un[k]+un[k-1])/2 for k in range(1,len(un))]; y=[g[k]/dt for k in range(1,len(un))]
    else: al=un; y=g
    N=len(y)
    for a in tapers:
        n=3+2*K
        A=[[0.0]*n for _ in range(n)]; b=[0.0]*n
        for k in range(N):
            w=tukey((k+0.5)/N,a); x=[1.0,math.cos(al[k]),math.sin(al[k])]
            for h in range(2,K+2): x+= [math.cos(h*al[k]), math.sin(h*al[k])]
            for i in range(n):
                b[i]+=w*x[i]*y[k]
                for j in range(n): A[i][j]+=w*x[i]*x[j]
        th=solve3(A,b); res[a].append((th[1],th[2]))
        est[a].append(math.sqrt(sum(th[3+i]**2 for i in range(2*K))/(2*K)))
base=None
for a in tapers:
    I=[r[0] for r in res[a]]; Q=[r[1] for r in res[a]]
    s=math.sqrt((st.pvariance(I)+st.pvariance(Q))/2)
    if base is None: base=s
    # white-noise cost of the taper: (Σw²·N)/(Σw)² for the fit
    w=[tukey((k+0.5)/10000,a) for k in range(10000)]; cost=math.sqrt(sum(x*x for x in w)*len(w))/sum(w)
    mi,mq=st.mean(I),st.mean(Q); e=est[a]
    cov=st.mean([1.0 if abs(i-mi)<2*x else 0.0 for i,x in zip(I,e)]+[1.0 if abs(q-mq)<2*x else 0.0 for q,x in zip(Q,e)])
    print(f'{scen.split("/")[-1]} {dur}s {extra} taper {a}: σ_IQ {s:.3e} ({s/base:.3f}× rect) σ_I {st.pstdev(I):.2e} σ_Q {st.pstdev(Q):.2e}; white cost {cost:.4f}; side-bin σ̂ {st.mean(e)/s:.2f}× σ_IQ, |err|<2σ̂ {cov:.2f}')
