# yaml-language-server: $schema=../../schemas/case.schema.json
#
# Self-propelled pufferfish with rigid dorsal, anal and caudal fins (thesis Ch. 5, Case 1),
# cases.md section 5. SI units. Body B0 free in all six DOFs; each fin on an actuated hinge along
# its base, phi(t) = A sin(omega t + psi): dorsal and anal in phase, caudal pi out of phase.
#
# Until fishmesh computes mass properties from the shapes, they are written here from the same
# shapes (uniform ellipsoid body, thin-plate fins), all at the density of water.
name: pufferfish
description: >
  Pufferfish body (ellipsoid L x W x H = 0.11 x 0.04 x 0.03 m) with rigid dorsal, anal and caudal
  fins flapping at omega = 21.4 rad/s (thesis Table 5.1, Case 1).
dimension: 3

params:
  L: 0.11                   # body length
  W: 0.04                   # body width
  H: 0.03                   # body height
  rho: 1000                 # assumption: body and fins at the density of water (neutral buoyancy)
  omega: 21.4               # rad/s, Case 1 (experiment at 1 BL/s)
  T: 2*pi/omega
  A_dorsal: 0.94            # rad, Table 5.1 Case 1
  A_anal: 0.94
  A_caudal: 0.276
  psi_caudal: pi
  # Body: uniform ellipsoid, semi-axes a, b, c.
  a: L/2
  b: W/2
  c: H/2
  m_body: rho*4/3*pi*a*b*c
  # assumption: fin outlines are given only in figures (thesis Fig. 5.1-5.3). Dorsal and anal fins
  # are taken as plates 15 mm along the base by 18 mm high, set far back as on a porcupine/puffer
  # fish (base centred 37.5 mm behind mid-body); the caudal fin as a plate of chord 25 mm and span
  # 30 mm at the tail. Wedge sections thinning to zero: mean thickness 0.5 mm (1 mm at the root).
  fin_thickness: 0.0005
  dorsal_base: 0.015
  dorsal_height: 0.018
  fin_x: -0.0375                          # base centre of dorsal and anal fins, body frame
  fin_z: c*sqrt(1 - (fin_x/a)^2)          # where the base meets the body surface
  m_dorsal: rho*dorsal_base*dorsal_height*fin_thickness
  caudal_chord: 0.025
  caudal_span: 0.03
  m_caudal: rho*caudal_chord*caudal_span*fin_thickness

fluid:
  density: 1000
  viscosity: 1.0e-6

time:
  dt: T/500                 # thesis Sec. 5.1.3
  end: 30*T                 # 30 cycles, as the thesis
  period: T

bodies:
  - name: body
    mass: m_body
    inertia: [m_body*(b^2 + c^2)/5, m_body*(a^2 + c^2)/5, m_body*(a^2 + b^2)/5, 0, 0, 0]
    volume: 4/3*pi*a*b*c
    shape: {ellipsoid: {length: L, width: W, height: H}}
  # Fin frames: origin on the hinge, axes parallel to the body's at phi = 0; each fin is a plate in
  # the frame's x-z plane.
  - name: dorsal
    mass: m_dorsal
    center_of_mass: [0, 0, dorsal_height/2]
    inertia: [m_dorsal*dorsal_height^2/12, m_dorsal*(dorsal_base^2 + dorsal_height^2)/12, m_dorsal*dorsal_base^2/12, 0, 0, 0]
    volume: dorsal_base*dorsal_height*fin_thickness
  - name: anal
    mass: m_dorsal
    center_of_mass: [0, 0, -dorsal_height/2]
    inertia: [m_dorsal*dorsal_height^2/12, m_dorsal*(dorsal_base^2 + dorsal_height^2)/12, m_dorsal*dorsal_base^2/12, 0, 0, 0]
    volume: dorsal_base*dorsal_height*fin_thickness
  - name: caudal
    mass: m_caudal
    center_of_mass: [-caudal_chord/2, 0, 0]
    inertia: [m_caudal*caudal_span^2/12, m_caudal*(caudal_chord^2 + caudal_span^2)/12, m_caudal*caudal_chord^2/12, 0, 0, 0]
    volume: caudal_chord*caudal_span*fin_thickness

joints:
  # Dorsal and anal fins flap about their base line (body x axis); the caudal fin about the
  # vertical line where it meets the tail.
  - name: dorsal_hinge
    parent: body
    child: dorsal
    origin: [fin_x, 0, fin_z]
    axis: [1, 0, 0]
    actuated: {angle: {law: sine, amplitude: A_dorsal, omega: omega, phase: 0}}
  - name: anal_hinge
    parent: body
    child: anal
    origin: [fin_x, 0, -fin_z]
    axis: [1, 0, 0]
    actuated: {angle: {law: sine, amplitude: A_anal, omega: omega, phase: 0}}
  - name: caudal_hinge
    parent: body
    child: caudal
    origin: [-a, 0, 0]
    axis: [0, 0, 1]
    actuated: {angle: {law: sine, amplitude: A_caudal, omega: omega, phase: psi_caudal}}

reference:
  body: body                # all six DOFs free (3D default): self-propelled

backend: vacuum
