# yaml-language-server: $schema=../../schemas/case.schema.json
#
# Passive flapping wing (thesis Sec. 4.2; Toomey and Eldredge 2008), cases.md section 4. 2D, serial:
# a driven leading ellipse B0 and a trailing ellipse B1 on a passive spring-damper hinge.
name: passive-flapping
description: >
  Two ellipses of chord 0.051 m (aspect 5, density 5080 kg/m^3) joined by a passive hinge
  (K = 0.068 N m/rad, R = 0.0039 N m s/rad); the leading one translates and pitches with the
  smoothed hovering kinematics of Toomey and Eldredge, f = 0.15 Hz.
dimension: 2

params:
  c: 0.051                  # chord of each ellipse, m
  aspect: 5
  d: 0.0025                 # gap from each ellipse's tip to the hinge, m
  rho_wing: 5080            # kg/m^3
  f: 0.15                   # Hz
  w: 2*pi*f
  A: 0.071                  # stroke amplitude (peak to peak), m
  beta: pi/4                # pitch amplitude
  sigma: 0.628              # sigma_r = sigma_t
  Gr_max: tanh(sigma)       # 0.5567, as cases.md gives
  # G_t(t) = integral of tanh(sigma cos(w t)) dt has no closed form: its Fourier sine series,
  # sum b_k sin(k w t)/(k w), with b_k the cosine coefficients of tanh(sigma cos x), computed by
  # quadrature for sigma = 0.628 (b_7 = -2.3e-5 is dropped: 3e-6 relative).
  b1: 0.5732272821198583
  b3: -0.017157456934157007
  b5: 0.0006260295654426099
  # assumption: G_t,max is the series' maximum, 0.61441, so that X reaches A/2; cases.md gives
  # 0.6178 (0.55 % more), which would make the stroke 0.55 % short of A.
  Gt_max: b1/w - b3/(3*w) + b5/(5*w)
  Re: 100
  K: 0.068                  # N m/rad (per metre of span, 2D)
  R: 0.0039                 # N m s/rad

fluid:
  density: 1000
  viscosity: 2*pi*beta*sigma*f*c^2/tanh(sigma)/Re   # from Re_r = 100

time:
  dt: (1/f)/500
  end: 2/f                  # two cycles, as the published comparison
  period: 1/f

bodies:
  - name: B0
    density: rho_wing
    shape: {ellipse: {length: c, width: c/aspect}}
  - name: B1
    density: rho_wing
    shape: {ellipse: {length: c, width: c/aspect}}

joints:
  - name: hinge
    parent: B0
    child: B1
    origin: [-(c/2 + d), 0, 0]
    child_origin: [c/2 + d, 0, 0]
    passive: {stiffness: K, damping: R}

reference:
  body: B0
  dofs:
    # X(t) = A/2 G_t(t)/G_t,max C(t), C(t) = (tanh(8 f t - 2) + tanh 2)/(1 + tanh 2)
    x: {prescribed: "A/2*(b1*sin(w*t)/w + b3*sin(3*w*t)/(3*w) + b5*sin(5*w*t)/(5*w))/Gt_max*(tanh(8*f*t - 2) + tanh(2))/(1 + tanh(2))"}
    y: locked
    # alpha(t) = -beta G_r(t)/G_r,max
    yaw: {prescribed: "-beta*tanh(sigma*cos(w*t))/Gr_max"}

# The Navier-Stokes backend (man 7 fishkit-ib): h = c/32 (6.4 cells across an ellipse's minor
# axis c/5). cases.md: a 20c x 30c domain, the joint at the centre, u = 0 on three sides, ambient
# pressure on the right. assumption: an 8c x 8c domain around the joint's start (the stroke spans
# 1.4c, the two wings 2.1c) to keep the run short. The right end at ambient pressure (`pressure`:
# p = 0 where the flow leaves, the ambient's total pressure 0 where it comes in; man fishkit-ib).
# An outlet there would act as a slip wall in a box closed everywhere else (no net flux through
# it): measured 2026-12-22, the included angle -10.23 / 10.82 deg with an outlet, -10.31 / 10.80
# with the ambient end (-10.32 / 10.78 since 2026-12-25, the loads held in the earth frame over a
# step, man fishrun).
backend: ib
backends:
  ib:
    cells: [256, 256]
    cell_size: c/32
    origin: [-4*c, -4*c, 0]
    boundaries: {x: [wall, pressure], y: [wall, wall]}

output:
  series_every: 5
