# The reference model: the upper limb of Pennestri, Stefanelli, Valentini, Vita, "Virtual
# musculo-skeletal model for the biomechanical analysis of the upper limb", J. Biomech. 40
# (2007) 1350-1361. Format: docs/model-file.md.
#
# Every number below is the paper's, as printed, in the paper's units (mm, kg, kg*mm^2, deg,
# N). The loader converts to SI. Where the paper is silent (gravity, the unit of the velocity
# scale, the reference subject) the choice is stated in a comment.
#
# Frames (docs/model-file.md, "Frames"): global frame at the shoulder centre O, X anterior,
# Y medial, Z superior. Segment axes in the reference posture (arm hanging, elbow extended,
# palm forward): x distal along the mechanical axis, y medial, z anterior.

name: pennestri2007
description: >-
  Pennestri et al. (2007) upper limb: humerus, ulna, radius, hand; 24 muscles (Table 2),
  joint points (Table 3), masses and inertias (Table 4), joint limits and weights (Table 1,
  Section 2.2).

# Reference subject, for scaling (asw_scaleModel). The paper does not describe its subject.
# Stature and mass are the mean young adult male of de Leva (1996, J. Biomech. 29:1223),
# 1741 mm and 73.0 kg. His segment-mass fractions (upper arm 2.71 %, forearm 1.62 %, hand
# 0.61 % of body mass) make Table 4's humerus (1.89 kg) the upper arm of a 70 kg body and its
# forearm (radius + ulna, 1.25 kg) that of a 77 kg body. Table 4's hand (0.81 kg, "grabbing")
# is heavy: it is the hand of a 133 kg body, about 1.8 times a 73 kg subject's 0.45 kg.
subject:
  stature_m: 1.741
  body_mass_kg: 73.0

# Not given in the paper: standard gravity along -Z (Z superior).
gravity_m_s2: [0, 0, -9.81]

# Eq. 7 writes v = V / 2.5 without a unit. Read here as V in m/s divided by 2.5 m/s: the
# lengthening velocity of the muscle-tendon unit at which v = 1 is 2.5 m/s.
velocity_scale_m_s: 2.5

# Table 2's attachment points are in each segment's frame with the origin at the segment's
# proximal joint point (O for the humerus, B for the ulna, A for the radius, D for the hand),
# with the segment's axes; trunk ("rest of the body") points are in the global frame,
# relative to O. The loader adds the proximal joint point's CoM-frame coordinates (below) to
# put every point in the CoM frame: humerus + O = (-140, 0, 0), ulna + B = (-78, 0, 0),
# radius + A = (-159, 0, 0), hand + D = (-51, 0, 0).
muscle_point_origin: proximal_joint

# Table 4 (mass, and moments of inertia about the local x, y, z axes through the centre of
# mass; "including muscles"). Table 4's columns are in the order humerus, radius, ulna, hand.
# Table 3: joint points in each body's centre-of-mass frame. Table 3's parameter list puts the
# sign into the name: its row "-d_h  140" means d_h = 140 mm, so O lies at x = -d_h = -140 mm
# (proximal of the centre of mass). The values: d_h = 140, e_h = 140, b_h = 32, d_r = 159,
# e_r = 81, c_r = 71, d_u = 78, d_p = 51, e_p = 19 mm. Table 3's two hand rows are printed
# under the label P; the first (x = -d_p) is the wrist D, the second (x = e_p) the grip point P.
bodies:
  humerus:
    mass_kg: 1.89                         # Table 4
    inertia_kgmm2: [1890, 14592, 14592]   # Table 4, about x, y, z
    points_mm:                            # Table 3
      O: [-140, 0, 0]                     # (-d_h, 0, 0): shoulder centre
      A: [140, -16, 0]                    # (e_h, -b_h/2, 0): spherical joint with the radius
      B: [140, 16, 0]                     # (e_h, b_h/2, 0): revolute joint with the ulna
  ulna:
    mass_kg: 0.752                        # Table 4
    inertia_kgmm2: [300, 4170, 4170]      # Table 4
    points_mm:                            # Table 3
      B: [-78, 0, 0]                      # (-d_u, 0, 0)
  radius:
    mass_kg: 0.498                        # Table 4
    inertia_kgmm2: [540, 3122, 3122]      # Table 4
    points_mm:                            # Table 3
      A: [-159, 0, 0]                     # (-d_r, 0, 0)
      C: [71, 32, 0]                      # (c_r, b_h, 0): guide on the ulna's axis
      D: [81, 0, 0]                       # (e_r, 0, 0): universal joint with the hand
  hand:
    mass_kg: 0.81                         # Table 4 (hand grabbing; heavy, see subject)
    inertia_kgmm2: [2200, 3769, 3769]     # Table 4
    points_mm:                            # Table 3
      D: [-51, 0, 0]                      # (-d_p, 0, 0): wrist
      P: [19, 0, 0]                       # (e_p, 0, 0): grip point (knob)

# Table 1: joint angle limits (male subject); Section 2.2: standard weights of Eq. 1
# (0.7 for alpha1, 3, 4, 5; 0.8 for alpha2, 6, 9; 1.0 for alpha7, 8).
# alpha2 is internal rotation (the right-hand turn about the humerus axis pointing up,
# docs/model.md §5): -80..45 deg is 80 deg of external and 45 of internal rotation.
angles:
  alpha1: {min_deg: -90,  max_deg: 135, weight: 0.7}  # humerus about global Y
  alpha2: {min_deg: -80,  max_deg: 45,  weight: 0.8}  # humerus about global Z, internal +
  alpha3: {min_deg: -100, max_deg: 25,  weight: 0.7}  # humerus about global X
  alpha4: {min_deg: -140, max_deg: 0,   weight: 0.7}  # ulna vs humerus about humerus y
  alpha5: {min_deg: -140, max_deg: 0,   weight: 0.7}  # radius vs humerus about humerus y
  alpha6: {min_deg: 0,    max_deg: 15,  weight: 0.8}  # radius vs humerus about humerus z
  alpha7: {min_deg: -180, max_deg: 0,   weight: 1.0}  # radius vs humerus about humerus x
  alpha8: {min_deg: -80,  max_deg: 80,  weight: 1.0}  # hand vs radius about radius y
  alpha9: {min_deg: -25,  max_deg: 50,  weight: 0.8}  # hand vs radius about radius z

# Table 2: the 24 muscles (1..22 with 8bis and 10bis), in the order of their numbers.
# origin = Table 2's "1st link" point, insertion = its "2nd link" point. The group headings
# of Table 2 give the bodies; for each heading the order was checked against the segment
# lengths in the proximal-origin frames (humerus O..A/B: x = 0..280 mm; radius A..D:
# x = 0..240; ulna from B, at least 230 long since its axis passes radius C at x = 230 in the
# reference posture; hand D..P: x = 0..70):
#  - "humerus to rest of the body" (1-7, 8bis): the 1st-link points are trunk points near the
#    shoulder (e.g. latissimus dorsi (-35, 90, -125): posterior, medial, below O), the
#    2nd-link points lie on the humerus (x = -14..252). So origin = trunk, insertion = humerus.
#  - "radius to rest of the body" (10bis), "ulna to rest of the body" (8): origin = trunk
#    (the same shoulder points as 8bis / near it), insertion = radius / ulna (x = 38).
#  - "humerus to ulna" (9, 10), "humerus to radius" (11-13), "humerus to hand" (14-17, 19,
#    20): the 1st-link x values (78..265) lie on the humerus, the 2nd-link ones fit the
#    named distal body (ulna 38..42, radius 33..238, hand 3..38). Origin = humerus.
#  - "ulna to radius" (18, 21), "ulna to hand" (22): origin = ulna, insertion = the other.
#    For 18 both orders fit the lengths; the heading's order is kept (pronator quadratus:
#    distal ulna to distal radius, as in anatomy).
# group: the muscle group that a study's strength factor applies to. The biceps and triceps
# parts keep their anatomical group even where this model attaches them differently (8bis
# spans only the shoulder).
# Root innervation (`roots`, not in the paper): the relative share of each muscle's motor
# innervation per spinal root, which weakens it by a spinal cord lesion (subject profiles
# with `isncsci`); sources and the weighting rule in docs/profiles.md.
muscles:
  # --- Table 2, "Muscles connecting humerus to rest of the body"
  - name: coracobrachialis
    label: "1"
    group: shoulder
    l0_mm: 200
    F0_N: 63
    origin:    {body: trunk,   point_mm: [20, 30, 35]}
    insertion: {body: humerus, point_mm: [174, 21, 0]}
    roots: {C5: 1, C6: 1, C7: 1}             # docs/profiles.md, "Root innervation"
  - name: deltoid
    label: "2"
    group: shoulder
    l0_mm: 170
    F0_N: 240
    origin:    {body: trunk,   point_mm: [-30, 40, 15]}
    insertion: {body: humerus, point_mm: [106, -24, -11]}
    roots: {C5: 2, C6: 1}                    # docs/profiles.md, "Root innervation"
  - name: latissimus_dorsi
    label: "3"
    group: shoulder
    l0_mm: 135
    F0_N: 360
    origin:    {body: trunk,   point_mm: [-35, 90, -125]}
    insertion: {body: humerus, point_mm: [0, 0, -13]}
    roots: {C6: 1, C7: 1, C8: 1}             # docs/profiles.md, "Root innervation"
  - name: pectoralis_major
    label: "4"
    group: shoulder
    l0_mm: 190
    F0_N: 210
    origin:    {body: trunk,   point_mm: [45, 95, -125]}
    insertion: {body: humerus, point_mm: [17, -13, 0]}
    roots: {C5: 1, C6: 1, C7: 2, C8: 2, T1: 2} # docs/profiles.md, "Root innervation"
  - name: supraspinatus
    label: "5"
    group: shoulder
    l0_mm: 90
    F0_N: 98
    origin:    {body: trunk,   point_mm: [-20, 90, 35]}
    insertion: {body: humerus, point_mm: [-14, 17, 27]}
    roots: {C5: 1, C6: 1}                    # docs/profiles.md, "Root innervation"
  - name: infraspinatus
    label: "6"
    group: shoulder
    l0_mm: 105
    F0_N: 210
    origin:    {body: trunk,   point_mm: [-15, 80, -40]}
    insertion: {body: humerus, point_mm: [28, -19, 27]}
    roots: {C5: 2, C6: 1}                    # docs/profiles.md, "Root innervation"
  - name: trapezius
    label: "7"
    group: shoulder
    l0_mm: 100
    F0_N: 240
    origin:    {body: trunk,   point_mm: [0, 80, 10]}
    insertion: {body: humerus, point_mm: [31, 0, 24]}
    roots: {C3: 1, C4: 1}                    # docs/profiles.md, "Root innervation"
  # --- Table 2, "Muscles connecting ulna to rest of the body"
  - name: biceps_brachii_ulna
    label: "8"
    group: elbow_flexor
    l0_mm: 270
    F0_N: 90
    origin:    {body: trunk, point_mm: [0, -15, 10]}
    insertion: {body: ulna,  point_mm: [38, 0, 10]}
    roots: {C5: 2, C6: 1}                    # docs/profiles.md, "Root innervation"
  # --- Table 2, "Muscles connecting humerus to rest of the body"
  - name: biceps_brachii_humerus
    label: "8bis"
    group: elbow_flexor
    l0_mm: 230
    F0_N: 47
    origin:    {body: trunk,   point_mm: [0, -15, 10]}
    insertion: {body: humerus, point_mm: [252, 21, 0]}
    roots: {C5: 2, C6: 1}                    # docs/profiles.md, "Root innervation"
  # --- Table 2, "Muscles connecting humerus to ulna"
  - name: anconeus
    label: "9"
    group: elbow_extensor
    l0_mm: 75
    F0_N: 40
    origin:    {body: humerus, point_mm: [265, 5, -19]}
    insertion: {body: ulna,    point_mm: [42, 12, 29]}
    roots: {C6: 1, C7: 1, C8: 1}             # docs/profiles.md, "Root innervation"
  - name: triceps_brachii_ulna
    label: "10"
    group: elbow_extensor
    l0_mm: 210
    F0_N: 108
    origin:    {body: humerus, point_mm: [78, 11, -10]}
    insertion: {body: ulna,    point_mm: [38, -27, -15]}
    roots: {C6: 1, C7: 2, C8: 1}             # docs/profiles.md, "Root innervation"
  # --- Table 2, "Muscles connecting radius to rest of the body"
  - name: triceps_brachii_radius
    label: "10bis"
    group: elbow_extensor
    l0_mm: 285
    F0_N: 135
    origin:    {body: trunk,  point_mm: [-25, 20, -20]}
    insertion: {body: radius, point_mm: [38, 27, -20]}
    roots: {C6: 1, C7: 2, C8: 1}             # docs/profiles.md, "Root innervation"
  # --- Table 2, "Muscles connecting humerus to radius"
  - name: brachialis
    label: "11"
    group: elbow_flexor
    l0_mm: 105
    F0_N: 167
    origin:    {body: humerus, point_mm: [176, -8, 16]}
    insertion: {body: radius,  point_mm: [33, 5, 10]}
    roots: {C5: 1, C6: 1}                    # docs/profiles.md, "Root innervation"
  - name: brachioradialis
    label: "12"
    group: elbow_flexor
    l0_mm: 220
    F0_N: 45
    origin:    {body: humerus, point_mm: [246, -27, 0]}
    insertion: {body: radius,  point_mm: [238, -12, 0]}
    roots: {C5: 2, C6: 1}                    # docs/profiles.md, "Root innervation"
  - name: pronator_teres
    label: "13"
    group: forearm_rotator
    l0_mm: 70
    F0_N: 54
    origin:    {body: humerus, point_mm: [220, 33, -5]}
    insertion: {body: radius,  point_mm: [55, -11, 24]}
    roots: {C6: 2, C7: 1}                    # docs/profiles.md, "Root innervation"
  # --- Table 2, "Muscles connecting humerus to hand"
  - name: cubitalis_anterior
    label: "14"
    group: wrist_flexor
    l0_mm: 255
    F0_N: 35
    origin:    {body: humerus, point_mm: [149, 24, 5]}
    insertion: {body: hand,    point_mm: [6, 27, 7]}
    roots: {C7: 1, C8: 2, T1: 1}             # docs/profiles.md, "Root innervation"
  - name: flexor_carpi_ulnaris
    label: "15"
    group: wrist_flexor
    l0_mm: 255
    F0_N: 51
    origin:    {body: humerus, point_mm: [249, 27, 0]}
    insertion: {body: hand,    point_mm: [5, 30, 7]}
    roots: {C7: 1, C8: 2, T1: 1}             # docs/profiles.md, "Root innervation"
  - name: extensor_carpi_ulnaris
    label: "16"
    group: wrist_extensor
    l0_mm: 210
    F0_N: 42
    origin:    {body: humerus, point_mm: [249, 27, 0]}
    insertion: {body: hand,    point_mm: [5, 30, -7]}
    roots: {C7: 1, C8: 1}                    # docs/profiles.md, "Root innervation"
  - name: extensor_digitorum
    label: "17"
    group: hand
    l0_mm: 225
    F0_N: 46
    origin:    {body: humerus, point_mm: [242, 20, -20]}
    insertion: {body: hand,    point_mm: [38, 0, -10]}
    roots: {C6: 1, C7: 2, C8: 1}             # docs/profiles.md, "Root innervation"
  # --- Table 2, "Muscles connecting ulna to radius" (the paper spells it "Pronator quadrus")
  - name: pronator_quadratus
    label: "18"
    group: forearm_rotator
    l0_mm: 45
    F0_N: 78
    origin:    {body: ulna,   point_mm: [200, 12, 9]}
    insertion: {body: radius, point_mm: [236, -5, 12]}
    roots: {C8: 1, T1: 2}                    # docs/profiles.md, "Root innervation"
  # --- Table 2, "Muscles connecting humerus to hand"
  - name: flexor_digitorum_superficialis
    label: "19"
    group: hand
    l0_mm: 220
    F0_N: 45
    origin:    {body: humerus, point_mm: [227, 11, 21]}
    insertion: {body: hand,    point_mm: [5, -18, -6]}
    roots: {C7: 1, C8: 2, T1: 1}             # docs/profiles.md, "Root innervation"
  - name: flexor_carpi_radialis
    label: "20"
    group: wrist_flexor
    l0_mm: 235
    F0_N: 72
    origin:    {body: humerus, point_mm: [249, 27, 0]}
    insertion: {body: hand,    point_mm: [3, 12, 5]}
    roots: {C6: 1, C7: 2}                    # docs/profiles.md, "Root innervation"
  # --- Table 2, "Muscles connecting ulna to radius"
  - name: supinator_brevis
    label: "21"
    group: forearm_rotator
    l0_mm: 50
    F0_N: 30
    origin:    {body: ulna,   point_mm: [-13, -27, -12]}
    insertion: {body: radius, point_mm: [28, 10, -10]}
    roots: {C5: 1, C6: 2}                    # docs/profiles.md, "Root innervation"
  # --- Table 2, "Muscles connecting ulna to hand" (the paper: "Abductor digiti V")
  - name: abductor_digiti_v
    label: "22"
    group: hand
    l0_mm: 140
    F0_N: 36
    origin:    {body: ulna, point_mm: [115, -15, -5]}
    insertion: {body: hand, point_mm: [10, -18, -7]}
    roots: {C8: 1, T1: 1}                    # docs/profiles.md, "Root innervation"
