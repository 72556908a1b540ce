# yaml-language-server: $schema=../../schemas/case.schema.json
#
# Three-link discrete swimmer (thesis Sec. 4.1.1; Eldredge 2008), cases.md section 1.
# Nondimensional: body length a = 1, period T = 2 pi, fluid density 1; nu from Re = 200.
name: three-link
description: >
  Three identical ellipses (aspect ratio 10, gaps 0.2a) in a tree: the middle body is the free
  reference body, front and rear bodies are branches driven by theta1 = cos(t - pi/2),
  theta2 = -cos(t).
dimension: 2

params:
  a: 1.0                    # body length (major axis)
  aspect: 10                # major/minor axis ratio
  b: a/aspect               # minor axis
  gap: 0.2*a                # distance between the bodies' tips
  T: 2*pi                   # period (nondimensional time)
  Re: 200                   # Re = thetadot_max a^2 / nu, thetadot_max = 1
  rho_b: 1.0                # assumption: neutrally buoyant (Eldredge's swimmer), cases.md gives no density
  m: rho_b*pi*(a/2)*(b/2)   # ellipse mass per unit depth
  Izz: m*((a/2)^2 + (b/2)^2)/4

fluid:
  density: 1.0
  viscosity: a^2/Re

time:
  dt: T/500
  end: 2*T
  period: T

bodies:
  - name: B0
    mass: m
    inertia: [m*(b/2)^2/4, m*(a/2)^2/4, Izz, 0, 0, 0]
    shape: {ellipse: {length: a, width: b}}
  - name: B1
    mass: m
    inertia: [m*(b/2)^2/4, m*(a/2)^2/4, Izz, 0, 0, 0]
    shape: {ellipse: {length: a, width: b}}
  - name: B2
    mass: m
    inertia: [m*(b/2)^2/4, m*(a/2)^2/4, Izz, 0, 0, 0]
    shape: {ellipse: {length: a, width: b}}

# The hinges sit in the middle of each gap; B1 is in front (+x) of B0, B2 behind.
joints:
  - name: J1
    parent: B0
    child: B1
    origin: [a/2 + gap/2, 0, 0]
    child_origin: [-(a/2 + gap/2), 0, 0]
    # assumption: the front hinge's angle turns B1 about -z (cases.md gives theta1 without its
    # sense; thesis Fig. 4.1's frames are not in cases.md). About +z the wave runs from the tail to
    # the head and the swimmer goes backwards (on ib: mean U -0.077, V +0.020, alpha -0.65..0.31);
    # about -z it swims as Fig. 4.3 shows (mean U > 0, V < 0, alpha about -0.8..0.2).
    axis: [0, 0, -1]
    actuated: {angle: "cos(t - pi/2)"}
  - name: J2
    parent: B0
    child: B2
    origin: [-(a/2 + gap/2), 0, 0]
    child_origin: [a/2 + gap/2, 0, 0]
    actuated: {angle: "-cos(t)"}

# fishpost: lengths in units of one link's major axis a (Eldredge 2008's reference length).
post:
  length: a

reference:
  body: B0                  # free in x, y and yaw (the 2D defaults)

# The Navier-Stokes backend (man 7 fishkit-ib): h = a/40 (4 cells across an ellipse's minor
# axis b = a/10). cases.md: a 30a x 20a domain, the body 10a from the inlet and 8a from the upper
# boundary, u = 0 on the left, top and bottom, ambient pressure on the right. assumption: a 10a x
# 8a domain (the body 4a from the left and from the top and bottom) to keep the run short; the
# swimmer moves less than a over two periods. The right end at ambient pressure (`pressure`: p = 0
# where the flow leaves, the ambient's total pressure 0 where it comes in; man fishkit-ib). An
# outlet there would act as a slip wall in a box closed everywhere else (no net flux through it):
# measured 2026-12-22 (make validate's figures), alpha -0.8868 to 0.1226 rad, mean U 0.0855,
# V -0.0377 with an outlet; -0.8872 to 0.1226, 0.0855, -0.0379 with the ambient end (2026-12-25,
# the loads held in the earth frame over a step, man fishrun: -0.8860 to 0.1225, 0.0844, -0.0374).
backend: ib
backends:
  ib:
    cells: [400, 320]
    cell_size: 0.025
    origin: [-4, -4, 0]
    boundaries: {x: [wall, pressure], y: [wall, wall]}
