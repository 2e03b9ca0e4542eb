#!/usr/bin/python3
"""Edge accuracy of the double-integration chain against the truth (the
first table of identify/NOTES.md, "Axle motion"): flight228 seed 0, the
lateral acceleration solved per sample with the full layout, integrated on
the segment that ends at the first clipped sample, with several padding
choices and corners; local amplitude and phase of y_axle against the truth in
sliding one-period windows. Input made by dump_accel.c:

  make study
  build/study/dump_accel flight228 > build/flight228_accel.csv
  /usr/bin/python3 tests/identify/study/edge_padding.py build/flight228_accel.csv
"""
import sys
import numpy as np, scipy.signal as ss, sys
fs=1024.0
def load(f):
    d=np.genfromtxt(f,delimiter=',',names=True); return d
def extend(a, L, how):
    if how=='even': return np.concatenate([a[L:0:-1], a, a[-2:-L-2:-1]])
    if how=='zero': return np.concatenate([np.zeros(L), a, np.zeros(L)])
    if how=='odd': return np.concatenate([2*a[0]-a[L:0:-1], a, 2*a[-1]-a[-2:-L-2:-1]])
    return a
def chain(a, fc, how='odd15', L=0, order=4, taper=0.0):
    sos=ss.butter(order, fc, 'highpass', fs=fs, output='sos')
    x=ss.detrend(a, type='linear')
    n=len(x)
    if how in ('even','zero','odd'):
        x=extend(x,L,how)
    if taper>0:
        m=int(round(taper*fs)); w=0.5*(1-np.cos(np.pi*(np.arange(m)+0.5)/m)); x[:m]*=w; x[-m:]*=w[::-1]
    f=lambda y: ss.sosfiltfilt(sos,y)
    x=f(x); x=np.concatenate([[0],np.cumsum((x[1:]+x[:-1])/2)])/fs; x=f(x)
    x=np.concatenate([[0],np.cumsum((x[1:]+x[:-1])/2)])/fs; x=f(x)
    if how in ('even','zero','odd'): x=x[L:L+n]
    return x
def local(est, tru_full, i0, period=0.08):
    # returns centre times, amp ratio, phase err deg in sliding windows over the segment
    z=ss.hilbert(tru_full)[i0:i0+len(est)]
    w=int(period*fs); out=[]
    for c in range(w//2, len(est)-w//2, 8):
        sl=slice(c-w//2,c+w//2)
        A=np.vstack([z.real[sl], z.imag[sl]]).T
        co,*_=np.linalg.lstsq(A, est[sl], rcond=None)
        out.append((c, np.hypot(*co), np.degrees(np.arctan2(co[1],co[0]))))
    return np.array(out)

import numpy as np
def burg(x, p):
    x=np.asarray(x,float); N=len(x)
    f=x.copy(); b=x.copy(); a=np.array([1.0]); E=np.dot(x,x)/N
    for m in range(p):
        ff=f[m+1:]; bb=b[m:-1]
        k=-2*np.dot(ff,bb)/(np.dot(ff,ff)+np.dot(bb,bb))
        a=np.concatenate([a,[0]]); a=a+k*a[::-1]
        f_new=ff+k*bb; b_new=bb+k*ff
        f[m+1:]=f_new; b[m+1:]=b_new
    return a  # x[n] = -sum_{k>=1} a[k] x[n-k]
def predict(x, a, L):
    p=len(a)-1; y=list(x[-p:])
    for i in range(L):
        y.append(-np.dot(a[1:], y[-1:-p-1:-1]))
    return np.array(y[p:])
def ar_extend(x, fs, p=32, fit_s=1.0, ext_s=0.5, taper_s=0.2):
    nfit=min(len(x), int(fit_s*fs)); L=int(ext_s*fs); m=int(taper_s*fs)
    w=0.5*(1+np.cos(np.pi*(np.arange(m)+0.5)/m))  # 1 -> 0
    def one(seg):
        a=burg(seg[-nfit:], p); e=predict(seg[-nfit:], a, L)
        e[-m:]*=w
        if not np.all(np.isfinite(e)) or np.abs(e).max()>20*np.abs(seg[-nfit:]).max(): e=np.zeros(L)
        return e
    right=one(x); left=one(x[::-1])[::-1]
    return np.concatenate([left,x,right]), L

def chain_ar(a, fc, p=32, fit_s=1.0, ext_s=0.5, taper_s=0.2):
    x=ss.detrend(a,type='linear'); xe,L=ar_extend(x,fs,p,fit_s,ext_s,taper_s)
    sos=ss.butter(4,fc,'highpass',fs=fs,output='sos'); f=lambda y: ss.sosfiltfilt(sos,y)
    ct=lambda y: np.concatenate([[0],np.cumsum((y[1:]+y[:-1])/2)])/fs
    y=f(ct(f(ct(f(xe))))); return y[L:L+len(a)]

d=load(sys.argv[1]); t=d['t']; j=d['jdy']; lev=np.abs(j[t>18.2]).max()
iend=np.argmax((np.abs(np.abs(j)-lev)<1e-9*lev)); a=d['ay'][:iend]; tru=d['y_axle']
print('segment end (first clipped sample):', t[iend])
for name,fn in [('odd pad 15 samples (scipy default), no taper', lambda fc: chain(a,fc,'odd15',0)),
                ('dblint default: cosine taper 1/fc', lambda fc: chain(a,fc,'odd15',0,taper=1/fc)),
                ('cosine taper 0.2 s', lambda fc: chain(a,fc,'odd15',0,taper=0.2)),
                ('AR(32) prediction 1 s', lambda fc: chain_ar(a,fc,ext_s=1.0,taper_s=0.5))]:
  for fc in [2,2.5,3,4]:
    e=fn(fc); r=local(e,tru,0); tc=t[r[:,0].astype(int)]
    bad=(np.abs(r[:,1]-1)>0.02)|(np.abs(r[:,2])>1); m=tc>16
    tb=tc[m][bad[m]]; fb=tb.min() if len(tb) else np.inf
    mm=(tc>16)&(tc<17.6)
    print(f"{name:46s} fc={fc:3.1f}: accurate up to {t[iend]-fb:5.3f} s before the end; worst on 16-17.6 s: amp {np.abs(r[mm,1]-1).max()*100:6.2f}% phase {np.abs(r[mm,2]).max():6.2f} deg")
