# yaml-language-server: $schema=../../schemas/case.schema.json
#
# Peduncle-caudal cupping (thesis Sec. 4.1.3; Hu et al. 2016 experiment), cases.md section 3. 3D,
# serial: a rigid peduncle B0 with prescribed heave and pitch, towed forward, and a caudal fin B1
# fixed to it.
name: cupping-fin
description: >
  Caudal peduncle (a tapered slender body) with a zero-thickness caudal fin on a fixed joint; B0
  heaves 0.02 sin(2 pi t) m and pitches 0.2618 sin(2 pi t - pi/2) rad at f = 1 Hz while towed at
  u = f A / St.
dimension: 3

params:
  f: 1                      # Hz
  heave: 0.02               # m, S_T amplitude (eq. 4.8)
  pitch: 0.2618             # rad, A_R amplitude (eq. 4.8)
  St: 0.3                   # one of 0.2, 0.3, 0.4, 0.5 (cases.md section 3)
  A: 2*heave                # assumption: the Strouhal amplitude is the peak-to-peak heave
  u: f*A/St                 # towing speed, m/s
  # assumption: the peduncle's L x W x H is given only in a figure: a 40 mm long slender body
  # tapering from 12 x 20 mm to 4 x 12 mm (width x height), at the density of water.
  Lp: 0.04
  rho: 1000
  # assumption: the chord lengths at ray angles 7.5, 17.5, 27.5 and 37.5 deg are only in a figure
  # (thesis Fig. 4.13): 50, 55, 60 and 65 mm, a forked outline longer at the dorsal and ventral
  # edges, symmetric about the midline. The fin is a zero-thickness membrane of 0.5 kg/m^2 (0.5 mm
  # at the density of water).
  deg: pi/180

fluid:
  density: 1000
  viscosity: 1.0e-6

time:
  dt: (1/f)/500             # cases.md section 3
  end: 4/f
  period: 1/f

bodies:
  - name: peduncle
    density: rho
    shape: {slender: {from: 0, to: Lp, width: "0.012 - 0.008*s/Lp", height: "0.020 - 0.008*s/Lp"}}
  # The fin: rays fan out from the end of the peduncle, backwards (-x), from -37.5 to 37.5 deg
  # towards +z, and cup: each ray turns about the vertical root by phi = A(theta) sin(2 pi f t),
  # A = 16 - 0.4677 theta + 0.0068 theta^2 (degrees; eqs. 4.9-4.10, Table 4.2).
  # assumption: theta is measured from the fin's midline both ways (symmetric), as the chords are
  # given for 7.5 to 37.5 deg only; cases.md asks to check the units: degrees give A = 12.9 deg at
  # the middle rays and 8.0 deg at the edges, plausible for cupping; radians would not be.
  - name: caudal
    areal_density: 0.5
    deformation:
      fin_rays: {amplitude: {polynomial: [16, -0.4677, 0.0068]}, omega: 2*pi*f, degrees: true, symmetric: true}
    shape:
      fin:
        angles: [-37.5*deg, 37.5*deg]
        chords:
          angles: [-37.5*deg, -27.5*deg, -17.5*deg, -7.5*deg, 7.5*deg, 17.5*deg, 27.5*deg, 37.5*deg]
          lengths: [0.065, 0.060, 0.055, 0.050, 0.050, 0.055, 0.060, 0.065]
        root_direction: [0, 0, 1]
        ray_direction: [-1, 0, 0]

joints:
  - name: base
    parent: peduncle
    child: caudal
    type: fixed
    origin: [-Lp, 0, 0]

reference:
  body: peduncle
  dofs:
    x: {prescribed: u*t}                                   # towed forward
    y: {prescribed: "heave*sin(2*pi*f*t)"}                 # S_T, eq. 4.8
    z: locked
    roll: locked
    pitch: locked
    yaw: {prescribed: "pitch*sin(2*pi*f*t - pi/2)"}        # A_R, eq. 4.8 (a lateral pitching of the tail)

backend: vacuum

# fishpost: x is the tow (the carriage of Hu et al.'s experiment), so its drive's power is the
# towing power and P_c is the heave and pitch drive's (man fishpost).
post:
  tow: x
