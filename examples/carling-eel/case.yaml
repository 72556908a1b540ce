# yaml-language-server: $schema=../../schemas/case.schema.json
#
# Continuous anguilliform swimmer (thesis Sec. 4.1.2; Carling et al. 1998), cases.md section 2.
# 2D, serial: 8 equal segments of a slender body, 7 actuated hinges following a travelling wave.
name: carling-eel
description: >
  Carling's eel: l = 0.08 m cut into 8 equal segments of width
  w(s) = 0.0064 - 0.0048 (3 - 2 s/l) s^2/l^2, hinge angles from the midline wave of period
  T = 1.2 s (eq. 4.5), ramped in over the first period (eq. 4.6).
dimension: 2

params:
  l: 0.08                   # body length, m
  ds: l/8                   # segment length
  T: 1.2                    # period of the wave, s
  rho: 1000                 # assumption: neutrally buoyant, the density of water (per metre of depth)

fluid:
  density: 1000
  viscosity: 1.0e-6

time:
  dt: T/300                 # cases.md section 2
  end: 10*T
  period: T

# The midline wave: y = 0.125 l (s/l + 0.03125)/1.03125 sin(2 pi (s/l - t/T)). cases.md section 2:
# eq. 4.4 as printed has no length scale (y would reach 1 m on a 0.08 m fish); this is the form of
# Carling et al., reused by IBAMR's eel2d example (amplitude 0.125 l at the tail, wavelength l),
# the defaults of the midline drive.
# Segment frames: origin at the segment's front end on the midline, the segment towards -x. The
# hinges turn about -z so that a positive eq. 4.5 angle bends the body towards +y as y(s, t) does.
bodies:
  - name: S1
    density: rho
    shape: {slender: {width: "0.0064 - 0.0048*(3 - 2*s/l)*s^2/l^2", from: 0*ds, to: 1*ds}}
  - name: S2
    density: rho
    shape: {slender: {width: "0.0064 - 0.0048*(3 - 2*s/l)*s^2/l^2", from: 1*ds, to: 2*ds}}
  - name: S3
    density: rho
    shape: {slender: {width: "0.0064 - 0.0048*(3 - 2*s/l)*s^2/l^2", from: 2*ds, to: 3*ds}}
  - name: S4
    density: rho
    shape: {slender: {width: "0.0064 - 0.0048*(3 - 2*s/l)*s^2/l^2", from: 3*ds, to: 4*ds}}
  - name: S5
    density: rho
    shape: {slender: {width: "0.0064 - 0.0048*(3 - 2*s/l)*s^2/l^2", from: 4*ds, to: 5*ds}}
  - name: S6
    density: rho
    shape: {slender: {width: "0.0064 - 0.0048*(3 - 2*s/l)*s^2/l^2", from: 5*ds, to: 6*ds}}
  - name: S7
    density: rho
    shape: {slender: {width: "0.0064 - 0.0048*(3 - 2*s/l)*s^2/l^2", from: 6*ds, to: 7*ds}}
  - name: S8
    density: rho
    shape: {slender: {width: "0.0064 - 0.0048*(3 - 2*s/l)*s^2/l^2", from: 7*ds, to: 8*ds}}

joints:
  - name: H1
    parent: S1
    child: S2
    origin: [-ds, 0, 0]
    axis: [0, 0, -1]
    actuated: {midline: {length: l, period: T, segments: 8, hinge: 1, ramp: T}}
  - name: H2
    parent: S2
    child: S3
    origin: [-ds, 0, 0]
    axis: [0, 0, -1]
    actuated: {midline: {length: l, period: T, segments: 8, hinge: 2, ramp: T}}
  - name: H3
    parent: S3
    child: S4
    origin: [-ds, 0, 0]
    axis: [0, 0, -1]
    actuated: {midline: {length: l, period: T, segments: 8, hinge: 3, ramp: T}}
  - name: H4
    parent: S4
    child: S5
    origin: [-ds, 0, 0]
    axis: [0, 0, -1]
    actuated: {midline: {length: l, period: T, segments: 8, hinge: 4, ramp: T}}
  - name: H5
    parent: S5
    child: S6
    origin: [-ds, 0, 0]
    axis: [0, 0, -1]
    actuated: {midline: {length: l, period: T, segments: 8, hinge: 5, ramp: T}}
  - name: H6
    parent: S6
    child: S7
    origin: [-ds, 0, 0]
    axis: [0, 0, -1]
    actuated: {midline: {length: l, period: T, segments: 8, hinge: 6, ramp: T}}
  - name: H7
    parent: S7
    child: S8
    origin: [-ds, 0, 0]
    axis: [0, 0, -1]
    actuated: {midline: {length: l, period: T, segments: 8, hinge: 7, ramp: T}}

# The head is the reference body, free in x, y and yaw (2D defaults), its forward motion held
# through the ramp. Thesis Sec. 4.1.2 (Fig. 4.8): "as the first undulating period is taken as a
# transition stage, only the body shape is modified. Thus, the FSI induced forward velocity remains
# zero". assumption: only x is held; the text also says "no translational motion", but holding y
# (or y and yaw) as well makes the eel turn when it is let go (measured at h = l/53: a heading of
# 0.3 rad (x, y held) or 0.65 rad (x, y, yaw) by period 4, against 0.03 with x alone): the hold
# takes up the lateral recoil of the ramping stroke and the fluid keeps the impulse.
reference:
  body: S1
  dofs: {x: {held_until: T}}

# The Navier-Stokes backend (man 7 fishkit-ib): h = l/107 (8.5 cells across the head, 2 at the
# tail), a grid that follows the head along x. cases.md: the body 5 l from the outlet, u = 0 on
# three sides. assumption: a 6 l x 2.4 l domain (2 l ahead of the head, 3 l behind the tail),
# slip side walls, the front end an inlet of still water (the earth frame's u = 0 as the domain
# moves). The back end at ambient pressure as cases.md has it (`pressure`, man fishkit-ib; since
# 2026-12-22, before a convective outlet: the same mean speed over the last 3 periods, 0.36088
# wave speeds, the two series within 3e-5 of each other's largest values).
backend: ib
backends:
  ib:
    cells: [640, 256]
    cell_size: 0.00075
    origin: [-0.32, -0.096, 0]
    follow: true
    boundaries: {x: [pressure, inlet], y: [slip, slip]}

output:
  series_every: 5
