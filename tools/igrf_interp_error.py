#!/usr/bin/env python3
"""What evaluating the field at a lower rate and interpolating in between would cost.

A circular 500 km orbit at 97.4 deg inclination (the 3U scenario's), one orbit sampled at
10 Hz with the Earth's rotation, IGRF-14 degree 13 from ppigrf (an independent implementation)
in local north/east/down; the field evaluated every 0.5, 1, 2, 5 s and interpolated linearly in
between, against the field evaluated every 0.1 s. Prints the largest error per component.
(fsw/igrf/README.md quotes it: the flight software evaluates every step, which fits its budget.)

Usage: .venv/bin/python tools/igrf_interp_error.py
"""
import os, sys
import numpy as np, ppigrf, datetime, warnings
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from adcs_consts import MU_EARTH_M3_S2, R_EARTH_M  # noqa: E402
warnings.simplefilter("ignore")
# circular 500 km orbit, inclination 97.4 deg, one orbit at 10 Hz, geocentric sphere approx for the track
R=R_EARTH_M+500e3; mu=MU_EARTH_M3_S2; n=np.sqrt(mu/R**3); T=2*np.pi/n
t=np.arange(0,T,0.1); inc=np.radians(97.4); we=7.2921159e-5
u=n*t
x=np.cos(u); y=np.sin(u)*np.cos(inc); z=np.sin(u)*np.sin(inc)
lat=np.degrees(np.arcsin(z)); lon=np.degrees(np.arctan2(y,x)-we*t)
lon=(lon+180)%360-180
h=np.full_like(t,500.0)
be,bn,bu=ppigrf.igrf(lon,lat,h,datetime.datetime(2027,7,1))
B=np.column_stack([be.ravel(),bn.ravel(),bu.ravel()])
for every in (5,10,20,50):  # samples every 0.5, 1, 2, 5 s
    idx=np.arange(0,len(t),every)
    Bi=np.empty_like(B)
    for k in range(3):
        Bi[:,k]=np.interp(t,t[idx],B[idx,k])
    m=t<=t[idx[-1]]
    err=np.abs(Bi[m]-B[m]).max()
    print(f"evaluated every {every*0.1:.1f} s, linear in between: max error {err:.3f} nT (per component, local NED)")
