# YAML 1.1 merge keys (<<: *anchor) are not YAML 1.2: told as such, not as an unknown key
name: anchors
dimension: 2
time: {dt: 0.01, end: 0.1}
bodies:
  - &link {name: B0, density: 1000, shape: {ellipse: {length: 0.1, width: 0.02}}}
  - <<: *link
    name: B1
joints:
  - {name: J1, parent: B0, child: B1, origin: [-0.06, 0, 0], child_origin: [0.06, 0, 0], actuated: {angle: "0.3*sin(2*pi*t)"}}
reference: {body: B0}
backend: vacuum
