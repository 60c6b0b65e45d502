"""Prototype for a σ that holds at every length: is the residual power at the harmonics
2…K+1 of the rotation an honest estimate of the noise on the gyro's once-per-revolution I and Q?

Each trial's record comes from `northfinder simulate` (seed = trial); the gyro is fitted
`y = D + I·cos α + Q sin α` over its whole revolutions (a plain sine fit, no spin removal), and
its I's scatter over the trials is compared with two per-record estimates of σ_I:

- "white": the residuals' standard deviation × √(2/N), the white-noise estimate;
- "harmonics": the residuals fitted with cos kα, sin kα, k = 2…K+1 (jointly, so that D, I, Q
  cannot leak in), σ̂² = the mean of (c_k² + s_k²)/2: the noise as the record shows it beside the
  rotation frequency, whatever its colour, with 2K degrees of freedom.

Printed: each estimate's mean over the actual σ_I, and the fraction of trials with
|I − mean I| < 2σ̂. Pure Python (no NumPy), about 0.1 s a 72-s trial:

    cargo build --release -p northfinder-cli
    python3 bench/sidebins.py scenarios/navigation-grade.toml 72 100 4 'base.motion=[]'

(arguments: scenario, duration s, trials, K, then any `--set` values.) Measured 2026-12-15, 100
trials each (σ of a ratio ±7%): on the navigation-grade instrument with a still base the
harmonics give 1.06×, 1.02×, 0.96× of σ_I at 72, 144, 288 s (coverage 0.99, 0.92, 0.91), where
the white estimate, inflated by the 1.6″ pulses' quantization, gives 22–24×; with the scenario's
sway it gives 0.72–0.81× (coverage 0.95, 0.86, 0.82): there the error of I, 3× that of Q, is not
the isotropic noise beside the rotation frequency, and each motion term alone adds far less
(single terms 1.24–1.34e-7 against 3.14e-7 together, 72 s).
"""
import csv, math, subprocess, sys, os, statistics as st
B=os.environ.get('NORTHFINDER', os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'target', 'release', 'northfinder'))
scen, dur, trials, K = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
extra = sys.argv[5:]
def record(seed):
    out=f'/tmp/sb_{os.getpid()}.csv'
    subprocess.run([B,'simulate','--scenario',scen,'--seed',str(seed),'--set',f'sampling.duration_s={dur}','--out',out]+sum([['--set',e] for e in extra],[]),check=True,capture_output=True)
    rows=list(csv.reader(open(out)))
    head=rows[0]; rows=[[float(v) for v in r] for r in rows[1:]]
    return head, rows
def solve(A, b):
    n=len(b); M=[A[i][:]+[b[i]] for i in range(n)]
    for c in range(n):
        p=max(range(c,n),key=lambda r:abs(M[r][c])); M[c],M[p]=M[p],M[c]
        for r in range(n):
            if r!=c:
                f=M[r][c]/M[c][c]
                for k in range(c,n+1): M[r][k]-=f*M[c][k]
    return [M[i][n]/M[i][i] for i in range(n)]
def fit(alpha, y, harmonics):
    # regressors: 1, cos a, sin a, then cos ka, sin ka for k in harmonics
    def x(a): 
        v=[1.0, math.cos(a), math.sin(a)]
        for k in harmonics: v += [math.cos(k*a), math.sin(k*a)]
        return v
    n=3+2*len(harmonics)
    A=[[0.0]*n for _ in range(n)]; b=[0.0]*n
    for a,yy in zip(alpha,y):
        v=x(a)
        for i in range(n):
            b[i]+=v[i]*yy
            for j in range(n): A[i][j]+=v[i]*v[j]
    th=solve(A,b)
    res=[yy-sum(t*vi for t,vi in zip(th,x(a))) for a,yy in zip(alpha,y)]
    return th,res
I=[];Q=[];sh=[];sw=[]
for s in range(1,trials+1):
    head,rows=record(s)
    incr = head[2]=='gyro_dtheta_rad'
    t=[r[0] for r in rows]; enc=[r[1] for r in rows]; g=[r[2] for r in rows]
    # unwrap encoder
    un=[enc[0]]
    for e in enc[1:]:
        d=e-un[-1]; d-=2*math.pi*round(d/(2*math.pi)); un.append(un[-1]+d)
    # keep whole revolutions from the start
    total=abs(un[-1]-un[0]); m=int(total/(2*math.pi)+0.01)
    keep=[k for k in range(len(un)) if abs(un[k]-un[0]) < m*2*math.pi]
    if incr:
        dt=t[1]-t[0]
        alpha=[(un[k]+un[k-1])/2 for k in keep if k>0]; y=[g[k]/dt for k in keep if k>0]
    else:
        alpha=[un[k] for k in keep]; y=[g[k] for k in keep]
    th,res=fit(alpha,y,[])
    I.append(th[1]); Q.append(th[2])
    N=len(y)
    # white estimate: residual std
    sd=st.pstdev(res); sw.append(sd*math.sqrt(2/N))
    # harmonic side bins on the residuals, m revolutions: bins at k = 2..K+1 cycles per rev
    th2,_=fit(alpha,res,list(range(2,K+2)))
    p=[(th2[3+2*i]**2+th2[4+2*i]**2)/2 for i in range(K)]
    sh.append(math.sqrt(st.mean(p)))
sI=st.pstdev(I); sQ=st.pstdev(Q); mI=st.mean(I); mQ=st.mean(Q)
cov=lambda est: st.mean([1.0 if abs(i-mI)<2*e and abs(q-mQ)<2*e else 0.0 for i,q,e in zip(I,Q,est)])
covI=lambda est: st.mean([1.0 if abs(i-mI)<2*e else 0.0 for i,e in zip(I,est)])
print(f'{scen} {dur}s {extra} trials {trials}: actual σ_I {sI:.3e} σ_Q {sQ:.3e} | white {st.mean(sw)/sI:.2f}× cov {covI(sw):.2f} | harmonics 2..{K+1} {st.mean(sh)/sI:.2f}× cov {covI(sh):.2f}')
