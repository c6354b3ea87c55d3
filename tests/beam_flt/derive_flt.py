# Symbolic derivation of the flt element's section coefficient tables (beam/flt.c, coefficients()).
# SPDX-License-Identifier: GPL-2.0-or-later
# Run: python3 derive_flt.py   (sympy). Not a test: documentation of where the tables come from.
# A section point at offset p = (0, py, pz) from the DOF (shear-centre) axis, which runs through the rotor
# centre (R0 = (r, py, pz), so that the answer does not depend on where the reference axis is) is displaced by d = (u, v, w) + Rz(zeta) Ry(-beta) Rx(phi) p - p (Hodges & Dowell 1974 rotation
# sequence, sin zeta = v', sin beta = w'), expanded to second order. Section integrals replace
# 1, py, pz, py^2, py pz, pz^2 by m, m cy, m cz, Jyy, Jyz, Jzz. Printed: the kinetic-energy matrix D_M,
# the centrifugal-potential matrix (per Omega^2) and the gyroscopic matrix A - A^T (per Omega) over the
# generalised quantities (u, u', v, v', v'', w, w', w'', phi, phi').
import sympy as sp
eps = sp.Symbol('eps')
u,up,v,vp,vpp,w,wp,wpp,ph,php = sp.symbols('u up v vp vpp w wp wpp ph php')
ud,upd,vd,vpd,vppd,wd,wpd,wppd,phd,phpd = sp.symbols('ud upd vd vpd vppd wd wpd wppd phd phpd')
g = [u,up,v,vp,vpp,w,wp,wpp,ph,php]
gd = [ud,upd,vd,vpd,vppd,wd,wpd,wppd,phd,phpd]
py,pz,r,Sp,Cp = sp.symbols('py pz r sp cp')
def Rz(a): return sp.Matrix([[sp.cos(a),-sp.sin(a),0],[sp.sin(a),sp.cos(a),0],[0,0,1]])
def Rym(b): return sp.Matrix([[sp.cos(b),0,-sp.sin(b)],[0,1,0],[sp.sin(b),0,sp.cos(b)]])
def Rx(a): return sp.Matrix([[1,0,0],[0,sp.cos(a),-sp.sin(a)],[0,sp.sin(a),sp.cos(a)]])
p = sp.Matrix([0,py,pz])
# HD sequence: lag zeta (sin zeta = v'), flap beta (sin beta = w'), twist phi
Rot = Rz(sp.asin(eps*vp)) * Rym(sp.asin(eps*wp)) * Rx(eps*ph)
d = eps*sp.Matrix([u,v,w]) + Rot*p - p
d = d.applyfunc(lambda e: sp.series(e, eps, 0, 3).removeO())
d1 = d.applyfunc(lambda e: e.coeff(eps,1))
d2 = d.applyfunc(lambda e: e.coeff(eps,2))
print('d1 =', list(d1)); print('d2 =', list(d2))
rep = {x: xd for x,xd in zip(g,gd)}
d1dot = d1.subs(rep, simultaneous=True)
n = sp.Matrix([Sp,0,Cp])
R0 = sp.Matrix([r, py, pz])
P = sp.eye(3) - n*n.T
m,cy,cz,Jyy,Jyz,Jzz = sp.symbols('m cy cz Jyy Jyz Jzz')
def secint(e):
    e = sp.expand(e)
    poly = sp.Poly(e, py, pz)
    out = 0
    for (i,j),c in poly.terms():
        key = {(0,0):m,(1,0):m*cy,(0,1):m*cz,(2,0):Jyy,(1,1):Jyz,(0,2):Jzz}[(i,j)]
        out += c*key
    return sp.expand(out)
Tkin = secint(sp.Rational(1,2)*(d1dot.T*d1dot)[0])
Uc = secint(-sp.Rational(1,2)*((P*d1).T*(P*d1))[0] - ((P*R0).T*d2)[0])
Tg = secint((d1dot.T*(n.cross(d1)))[0])
Uc = sp.expand(Uc.subs(Cp**2, 1-Sp**2))
def quad(e, a, b):
    # coefficient matrix D with e = 1/2 a^T D b (sym for a==b) or e = a^T A b
    N=len(a); D=[[0]*N for _ in range(N)]
    for i in range(N):
        for j in range(N):
            if a is b:
                c = sp.diff(e, a[i], a[j])
            else:
                c = sp.diff(e, a[i], b[j])
            D[i][j]=sp.simplify(c)
    return D
names=['u','u1','v','v1','v2','w','w1','w2','p','p1']
for title,e,a,b in [('M',Tkin,gd,gd),('Kc (centrifugal, per Omega^2)',Uc,g,g),('A (gyro, per Omega: T = qd^T A q)',Tg,gd,g)]:
    D=quad(e,a,b); print('==',title)
    for i in range(10):
        for j in range(10):
            if D[i][j]!=0 and (a is not b or j>=i): print(f'  {names[i]},{names[j]}: {D[i][j]}')
print("==== simplified")
def simp(c):
    c = sp.expand(c)
    for _ in range(3):
        c = sp.expand(c.subs({Cp**3: Cp*(1-Sp**2)}).subs({Cp**2: 1-Sp**2}))
    return sp.factor_terms(sp.collect(c, [m, Jyy, Jzz, Jyz]))
for title,e,a,b in [('Kc',Uc,g,g),('G = A - A^T',Tg,gd,g)]:
    D=quad(e,a,b); print('==',title)
    for i in range(10):
        for j in range(10):
            val = D[i][j] if a is b else D[i][j]-D[j][i]
            val = simp(val)
            if val!=0 and (j>=i): print(f'  {names[i]},{names[j]}: {val}')
