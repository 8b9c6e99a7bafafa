# The corrected model for design use, version 2 (version 1, before the strength calibration
# and the three changes marked "v2" below, is engine/models/corrected-v1.yaml).
#
# The corrected model for design use: the bodies, joints, joint limits and weights of
# Pennestri, Stefanelli, Valentini, Vita, J. Biomech. 40 (2007) 1350-1361 (the reference model,
# engine/models/paper.yaml), with muscle attachment points and peak forces from published
# anatomy and modern upper-limb datasets. Format: docs/model-file.md. Every change against
# paper.yaml is marked "CHANGED" with its source; docs/muscles.md lists them with the checks.
#
# Sources (full references in docs/muscles.md, "Sources"):
#   [H05]  Holzbaur, Murray, Delp (2005), Ann. Biomed. Eng. 33:829-840: peak isometric forces
#          and paths. Values read from the public model files that carry them: OpenSim's
#          Models/Arm26/arm26.osim (triceps, biceps, brachialis; the acromion marker) and the
#          CusToM toolbox's Functions/Models/Muscles/ArmMusclesPennestri.m, which replaces this
#          paper's forces by Holzbaur's for the other muscles.
#   [S16]  Seth et al. (2016) shoulder model, deltoid force, as listed in the same CusToM file.
#   [M00]  Murray, Buchanan, Delp (2000), J. Biomech. 33:943-952: peak elbow moment arms.
#   [Su10] Sugisaki et al. (2010), J. Biomech. 43:2844-2847: triceps moment arm by MRI.
#   [PR]   polynomial moment-arm regressions of the elbow and wrist muscles published at
#          biomed.bas.bg (".../2012/02/MuscleArms.html"; the page does not name its source).
#   [HA19] Hik and Ackland (2019), J. Anat. 234:1-15: systematic review of glenohumeral
#          moment arms (which muscles elevate, depress and rotate the humerus).
#   [MA22] MyoArm 0.1 of MyoSuite (Caggiano et al. 2022; the MoBL upper extremity model with
#          the MyoHand forearm muscles), arm/assets/myoarm_assets.xml of github.com/MyoHub/myo_sim:
#          a second published set of peak forces, used for the calibration bounds.
#
# Strength calibration (v2): every F0_N below is a published value (or the sum of the
# published values of the anatomical muscles the line stands for), and F0_scale is the factor
# fitted to published isometric joint torques of healthy men, one factor per functional group,
# bounded by the published values (engine/models/calibration/healthy-male.yaml; the fit:
# `armsweep calibrate`; the result and the held-out comparison: docs/validation.md §4).
#
# Conversion of [H05] points: OpenSim humerus frame (x anterior, y proximal, z lateral, origin
# at the humeral head) to this model's humerus frame (x distal from O, y medial, z anterior):
# x = 280/290.4 * distance along the head-elbow line, y = -z, z = x. Forearm points are taken
# relative to the elbow centre (the midpoint of A and B), then moved to the ulna origin B
# (y - 16) or the radius origin A (y + 16). Trunk points: relative to the shoulder centre,
# X = x, Y = -z, Z = y.
#
# Straight lines: the model's muscles are straight lines from origin to insertion (no via
# points, no wrapping surfaces). Where [H05] wraps a path around the elbow (triceps,
# brachialis) the points below are chosen so that the straight line reproduces the published
# moment arms over the driving range (elbow flexion 30-90 deg); docs/muscles.md shows the
# residual differences near full extension and full flexion.

name: corrected
description: >-
  Pennestri et al. (2007) bodies, joints and limits with corrected muscle insertions and
  peak forces (Holzbaur et al. 2005 and others; docs/muscles.md), version 2: strength
  calibrated to published joint torques of healthy men (docs/validation.md).

# The subject, gravity and velocity scale are those of the reference model (paper.yaml).
subject:
  stature_m: 1.741
  body_mass_kg: 73.0
gravity_m_s2: [0, 0, -9.81]
velocity_scale_m_s: 2.5
muscle_point_origin: proximal_joint

# Bodies and joint points: unchanged from paper.yaml.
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
# docs/model.md §5): Table 1's -80..45 deg is 80 deg of external and 45 of internal rotation.
# The limits are Table 1's, not published ranges of motion: they shape the comfort index
# (Eq. 1) of the reference model, which this model keeps. Published ranges are wider on both
# sides but have the same sign pattern, external larger than internal (Boone and Azen 1979:
# 104 external, 69 internal; AAOS: 90 and 70).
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

# Muscles: the 24 of Table 2 in the same order and with the same labels. Unchanged numbers are
# the paper's (Table 2); no modern value was found for them or the paper's value is anatomical.
# Where new points change a muscle's length, l0 is the paper's L0 scaled so that l/l0 stays
# within 0.8-1.3 over the default turn (0.81-1.22; tests/validation/lnorm_turn.py and
# docs/muscles.md §5.4). The trapezius keeps the paper's points and l0 (0.57-0.94 there).
# Root innervation (`roots`, not in the paper): the relative share of each muscle's motor
# innervation per spinal root, which weakens it by a spinal cord lesion (subject profiles
# with `isncsci`); sources and the weighting rule in docs/profiles.md.
muscles:
  # --- shoulder (humerus to the rest of the body)
  - name: coracobrachialis
    label: "1"
    group: shoulder
    l0_mm: 200                                       # Table 2
    F0_N: 242.5                                      # CHANGED from 63: CORB [H05]
    F0_scale: 0.8819                                 # fitted, group shoulder_elevators
    origin:    {body: trunk,   point_mm: [20, 30, 35]}      # Table 2
    insertion: {body: humerus, point_mm: [174, 21, 0]}      # Table 2
    roots: {C5: 1, C6: 1, C7: 1}             # docs/profiles.md, "Root innervation"
  - name: deltoid
    label: "2"
    group: shoulder
    l0_mm: 150                                       # CHANGED from 170: new origin
    # CHANGED (v2) from 1103.5, the middle deltoid DELT2 [S16]: the anterior and middle
    # deltoid together, DELT1 1218.9 + DELT2 1103.5 N [S16]. Without its anterior fibres the
    # model had no prime shoulder flexor (34 N m of flexion with the arm hanging; docs/
    # validation.md §4).
    F0_N: 2322.4
    F0_scale: 0.8819                                 # fitted, group shoulder_elevators
    # CHANGED origin from (-30, 40, 15), 40 mm medial and posterior of the shoulder centre,
    # which made the deltoid an adductor: in v1 the acromion, the arm26 marker r_acromion
    # [H05] (5 mm anterior, 47 mm superior of the shoulder centre), a middle deltoid. CHANGED
    # (v2) to (20, 5, 45): 15 mm further anterior and 5 mm medial, towards the lateral
    # clavicle where the anterior fibres arise, so that the line stands for both parts: an
    # abductor and a flexor, the prime elevators of [HA19].
    origin:    {body: trunk,   point_mm: [20, 5, 45]}
    insertion: {body: humerus, point_mm: [106, -24, -11]}   # Table 2 (deltoid tuberosity)
    roots: {C5: 2, C6: 1}                    # docs/profiles.md, "Root innervation"
  - name: latissimus_dorsi
    label: "3"
    group: shoulder
    l0_mm: 130                                       # CHANGED from 135: new insertion
    F0_N: 1059                                       # CHANGED from 360: LAT1+LAT2+LAT3 [H05]
    F0_scale: 0.5000                                 # fitted, group shoulder_depressors
    origin:    {body: trunk,   point_mm: [-35, 90, -125]}   # Table 2
    # CHANGED insertion from (0, 0, -13), level with the shoulder centre and posterior, which
    # made it a flexor and external rotator: the floor of the intertubercular groove, 40 mm
    # below the shoulder centre on the anterior humerus. It now extends, adducts and
    # internally rotates the arm, the depressor role of [HA19].
    insertion: {body: humerus, point_mm: [40, 5, 12]}
    roots: {C6: 1, C7: 1, C8: 1}             # docs/profiles.md, "Root innervation"
  - name: pectoralis_major
    label: "4"
    group: shoulder
    l0_mm: 190                                       # Table 2
    F0_N: 1270                                       # CHANGED from 210: PECM1+PECM2+PECM3 [H05]
    F0_scale: 0.5000                                 # fitted, group shoulder_depressors
    origin:    {body: trunk,   point_mm: [45, 95, -125]}    # Table 2
    insertion: {body: humerus, point_mm: [17, -13, 0]}      # Table 2
    roots: {C5: 1, C6: 1, C7: 2, C8: 2, T1: 2} # docs/profiles.md, "Root innervation"
  - name: supraspinatus
    label: "5"
    group: shoulder
    l0_mm: 97                                        # CHANGED from 90: new insertion
    F0_N: 487.8                                      # CHANGED from 98: SUPSP [H05]
    F0_scale: 0.8819                                 # fitted, group shoulder_elevators
    origin:    {body: trunk,   point_mm: [-20, 90, 35]}     # Table 2
    # CHANGED insertion y from +17 (medial) to -17: the superior facet of the greater tubercle
    # is lateral. With +17 it turned adductor beyond 15 deg of abduction; now an abductor over
    # 0-60 deg, the elevator role of [HA19].
    insertion: {body: humerus, point_mm: [-14, -17, 27]}
    roots: {C5: 1, C6: 1}                    # docs/profiles.md, "Root innervation"
  - name: infraspinatus
    label: "6"
    group: shoulder
    l0_mm: 105                                       # Table 2 (still fits the new insertion)
    F0_N: 1210                                       # CHANGED from 210: INFSP [H05]
    F0_scale: 2.0991                                 # fitted, group external_rotators
    origin:    {body: trunk,   point_mm: [-15, 80, -40]}    # Table 2
    # CHANGED insertion z from +27 (anterior) to -27: the infraspinatus inserts on the posterior
    # facet of the greater tubercle. With +27 it was an internal rotator; now an external
    # rotator, the rotator-cuff role of [HA19].
    insertion: {body: humerus, point_mm: [28, -19, -27]}
    roots: {C5: 2, C6: 1}                    # docs/profiles.md, "Root innervation"
  # CHANGED (v2): Table 2's seventh muscle, a "trapezius" from the trunk to the humerus, has
  # no anatomical counterpart (the trapezius inserts on the clavicle and scapula, not the
  # humerus; this model has no scapula). The line now stands for the subscapularis, the
  # largest rotator-cuff muscle and the prime internal rotator [HA19], which the model lacked
  # (internal rotation strength 22 N m against a published 54.6 N m; docs/validation.md §4).
  - name: subscapularis
    label: "7"
    group: shoulder
    # Its length at neutral rotation (75.7 mm) over 1.05: on the plateau of f1 over the
    # driving range.
    l0_mm: 72
    F0_N: 1174.3                                     # SUBSC [MA22]
    F0_scale: 1.3099                                 # fitted, group internal_rotators
    # The subscapular fossa on the anterior face of the scapula, 75 mm medial, 10 mm posterior
    # and 35 mm inferior of the shoulder centre, to the lesser tubercle on the anterior
    # humeral head (20 mm distal, 8 mm medial, 22 mm anterior of it): an internal rotator with
    # a 23 mm moment arm at neutral rotation.
    origin:    {body: trunk,   point_mm: [-10, 75, -35]}
    insertion: {body: humerus, point_mm: [20, 8, 22]}
    roots: {C5: 1, C6: 1}                            # docs/profiles.md, "Root innervation"
  # --- biceps: both heads from the shoulder to the radial tuberosity
  - name: biceps_brachii_long
    label: "8"
    group: elbow_flexor
    l0_mm: 300                                       # CHANGED from 270: new insertion
    F0_N: 624.3                                      # CHANGED from 90: BIClong [H05]
    F0_scale: 0.6497                                 # fitted, group elbow_flexors
    # Origin: Table 2's point over the humeral head, which stands for the tendon's course
    # through the intertubercular groove in a straight-line model.
    origin:    {body: trunk,  point_mm: [0, -15, 10]}
    # CHANGED insertion from the ulna (38, 0, 10): the biceps inserts on the radial tuberosity,
    # arm26 BIC insertion [H05] (48 mm distal of the elbow centre, 8 mm anterior, on the radius
    # axis). This makes it a supinator in the pronated range as well as an elbow flexor.
    insertion: {body: radius, point_mm: [48, -6, 8]}
    roots: {C5: 2, C6: 1}                    # docs/profiles.md, "Root innervation"
  - name: biceps_brachii_short
    label: "8bis"
    group: elbow_flexor
    l0_mm: 285                                       # CHANGED from 230: new points
    F0_N: 435.56                                     # CHANGED from 47: BICshort [H05]
    F0_scale: 0.6497                                 # fitted, group elbow_flexors
    # CHANGED origin from (0, -15, 10): the coracoid process, arm26 BICshort-P1 [H05].
    origin:    {body: trunk,  point_mm: [22, 35, -5]}
    # CHANGED insertion from the distal humerus (252, 21, 0), which no head of the biceps
    # reaches: the radial tuberosity, as for the long head [H05].
    insertion: {body: radius, point_mm: [48, -6, 8]}
    roots: {C5: 2, C6: 1}                    # docs/profiles.md, "Root innervation"
  # --- elbow extensors: insert on the olecranon, proximal and posterior of the elbow axis
  - name: anconeus
    label: "9"
    group: elbow_extensor
    l0_mm: 37                                        # CHANGED from 75: new points
    F0_N: 350                                        # CHANGED from 40: ANC [H05]
    F0_scale: 1.3082                                 # fitted, group elbow_extensors
    # CHANGED origin from (265, 5, -19): the posterior face of the lateral epicondyle,
    # 10 mm proximal of the axis, 28 mm lateral.
    origin:    {body: humerus, point_mm: [270, -28, -3]}
    # CHANGED insertion from the ulna at (42, 12, 29), 42 mm distal of the axis and anterior,
    # which made it a flexor beyond 30 deg: the lateral face of the olecranon, 20 mm proximal
    # and 24 mm posterior of the axis (ulna frame y -26 = 10 mm lateral of the axis midpoint).
    # An extensor over 0-120 deg with the small moment arm of [PR] (5-10 mm).
    insertion: {body: ulna,    point_mm: [-20, -26, -24]}
    roots: {C6: 1, C7: 1, C8: 1}             # docs/profiles.md, "Root innervation"
  - name: triceps_brachii_lat_med
    label: "10"
    group: elbow_extensor
    l0_mm: 140                                       # CHANGED from 210: new points
    F0_N: 1248.6                                     # CHANGED from 108: TRIlat + TRImed [H05]
    F0_scale: 1.3082                                 # fitted, group elbow_extensors
    # CHANGED origin from (78, 11, -10): the line of action of the lateral and medial heads,
    # 140 mm below the shoulder centre and 25 mm posterior of the humeral axis; [H05]'s path
    # runs 25-37 mm behind the axis in the distal half of the humerus (via points TRI-P3, P4).
    origin:    {body: humerus, point_mm: [140, 0, -25]}
    # CHANGED insertion from the ulna at (38, -27, -15), 38 mm distal of the axis, which made
    # the triceps a flexor beyond 30 deg: the superior-posterior face of the olecranon, 20 mm
    # proximal and 15 mm posterior of the axis. [H05] inserts 10 mm proximal and 22 mm
    # posterior and wraps the path on a 16 mm cylinder at the elbow; without wrapping, this
    # point gives 20-25 mm over 30-90 deg of flexion as [Su10] and [M00] measured.
    insertion: {body: ulna,    point_mm: [-20, -16, -15]}
    roots: {C6: 1, C7: 2, C8: 1}             # docs/profiles.md, "Root innervation"
  - name: triceps_brachii_long
    label: "10bis"
    group: elbow_extensor
    l0_mm: 280                                       # CHANGED from 285: new points
    F0_N: 798.52                                     # CHANGED from 135: TRIlong [H05]
    F0_scale: 1.3082                                 # fitted, group elbow_extensors
    # CHANGED origin from (-25, 20, -20): the infraglenoid tubercle, arm26 TRIlong-P1 [H05].
    origin:    {body: trunk, point_mm: [-36, 23, -7]}
    # CHANGED insertion from the radius (38, 27, -20): the long head inserts on the olecranon
    # with the other heads (ulna), same point as triceps 10.
    insertion: {body: ulna,  point_mm: [-20, -16, -15]}
    roots: {C6: 1, C7: 2, C8: 1}             # docs/profiles.md, "Root innervation"
  # --- elbow flexors and forearm rotators
  - name: brachialis
    label: "11"
    group: elbow_flexor
    l0_mm: 118                                       # CHANGED from 105: new points
    F0_N: 987.26                                     # CHANGED from 167: BRA [H05]
    F0_scale: 0.6497                                 # fitted, group elbow_flexors
    # CHANGED origin from (176, -8, 16): arm26 BRA-P1 [H05] (168 mm below the shoulder centre),
    # on the anterior surface of the humerus (8 mm anterior of its axis).
    origin:    {body: humerus, point_mm: [168, 0, 8]}
    # CHANGED insertion from the radius (33, 5, 10): the brachialis inserts on the ulnar
    # tuberosity, arm26 BRA-P2 [H05] (24 mm distal of the elbow centre), 6 mm anterior of the
    # axis (the coronoid process) so that the straight line stays a flexor near extension,
    # where [H05] wraps the path on the elbow cylinder.
    insertion: {body: ulna,    point_mm: [25, -16, 6]}
    roots: {C5: 1, C6: 1}                    # docs/profiles.md, "Root innervation"
  - name: brachioradialis
    label: "12"
    group: elbow_flexor
    l0_mm: 260                                       # CHANGED from 220: new origin
    F0_N: 261.33                                     # CHANGED from 45: BRD [H05]
    F0_scale: 0.6497                                 # fitted, group elbow_flexors
    # CHANGED origin from (246, -27, 0), 34 mm above the elbow axis: the lateral supracondylar
    # ridge 75 mm above the axis, which gives the 70-77 mm peak moment arm of [M00]
    # (the 34 mm origin gave 33 mm).
    origin:    {body: humerus, point_mm: [205, -25, 5]}
    insertion: {body: radius,  point_mm: [238, -12, 0]}     # Table 2 (radial styloid)
    roots: {C5: 2, C6: 1}                    # docs/profiles.md, "Root innervation"
  - name: pronator_teres
    label: "13"
    group: forearm_rotator
    l0_mm: 115                                       # CHANGED from 70: new points
    F0_N: 566.2                                      # CHANGED from 54: PT [H05]
    F0_scale: 1.2163                                 # fitted, group pronators
    # CHANGED origin from (220, 33, -5), 60 mm above the elbow axis, which made it a 43 mm
    # elbow flexor at 90 deg: the medial epicondyle, 15 mm above the axis ([PR]: 12.5 mm).
    origin:    {body: humerus, point_mm: [265, 33, 0]}
    # CHANGED insertion from (55, -11, 24): the lateral face of the radius at mid-shaft,
    # 110 mm distal of A. The old points made it a supinator beyond 70 deg of pronation; now
    # a pronator over 0-135 deg.
    insertion: {body: radius,  point_mm: [110, -12, 8]}
    roots: {C6: 2, C7: 1}                    # docs/profiles.md, "Root innervation"
  # --- wrist and hand
  # CHANGED (v2): Table 2's "cubitalis anterior" is an old name of the flexor carpi ulnaris
  # (docs/model-file.md), which the table also lists as 15: the model had the ulnar wrist
  # flexor twice and no radial wrist extensor. The line now stands for the extensor carpi
  # radialis longus and brevis, the prime wrist extensors and radial deviators.
  - name: extensor_carpi_radialis
    label: "14"
    group: wrist_extensor
    l0_mm: 260                                       # l/l0 0.97-1.01 at 30-90 deg of elbow flexion
    F0_N: 589.5                                      # ECRL 337.3 + ECRB 252.2 [MA22]
    F0_scale: 0.6931                                 # fitted, group wrist_extensors
    # The lateral supracondylar ridge and epicondyle (between the two origins, 12 mm proximal
    # of the elbow axis and 31 mm lateral), to the dorsal bases of the second and third
    # metacarpals (10 mm distal of the wrist, 15 mm radial, 14 mm dorsal): a wrist extensor
    # (14 mm at neutral), radial deviator (15 mm) and a small elbow flexor (6-12 mm over 30-90
    # deg, as ECRL is [Ettema et al. 1998, Hum. Mov. Sci. 17:201]).
    origin:    {body: humerus, point_mm: [268, -31, -2]}
    insertion: {body: hand,    point_mm: [10, -15, -14]}
    roots: {C5: 1, C6: 2, C7: 1}                     # docs/profiles.md, "Root innervation"
  - name: flexor_carpi_ulnaris
    label: "15"
    group: wrist_flexor
    l0_mm: 255                                       # Table 2
    F0_N: 51                                         # Table 2
    F0_scale: 4.6401                                 # fitted, group wrist_flexors
    # CHANGED origin from (249, 27, 0), 31 mm above the elbow axis (a 31 mm elbow flexor):
    # the medial epicondyle lies next to the axis; 5 mm above and 3 mm anterior of it, the
    # common flexor origin ([PR]: flexor carpi radialis 3 mm at the elbow).
    origin:    {body: humerus, point_mm: [275, 30, 3]}
    insertion: {body: hand,    point_mm: [5, 30, 7]}        # Table 2 (pisiform)
    roots: {C7: 1, C8: 2, T1: 1}             # docs/profiles.md, "Root innervation"
  - name: extensor_carpi_ulnaris
    label: "16"
    group: wrist_extensor
    l0_mm: 255                                       # CHANGED from 210: new origin
    F0_N: 93.2                                       # CHANGED from 42: ECU [H05]
    F0_scale: 0.6931                                 # fitted, group wrist_extensors
    # CHANGED origin from the medial epicondyle (249, 27, 0): the common extensor origin on
    # the lateral epicondyle, 2 mm distal and 6 mm posterior of the axis, so that it extends
    # the elbow slightly as [PR] has it. Wrist extensor (-7 mm at neutral; [PR]: -5.7 mm).
    origin:    {body: humerus, point_mm: [282, -28, -6]}
    insertion: {body: hand,    point_mm: [5, 30, -7]}       # Table 2 (5th metacarpal base)
    roots: {C7: 1, C8: 1}                    # docs/profiles.md, "Root innervation"
  - name: extensor_digitorum
    label: "17"
    group: hand
    l0_mm: 260                                       # CHANGED from 225: new points
    F0_N: 46                                         # Table 2
    F0_scale: 0.6931                                 # fitted, group wrist_extensors
    # CHANGED origin from the medial side (242, 20, -20): the lateral epicondyle, with ECU.
    origin:    {body: humerus, point_mm: [282, -28, -6]}
    # CHANGED insertion from (38, 0, -10): the tendons under the extensor retinaculum, 10 mm
    # distal of the wrist and 15 mm dorsal, so that it extends the wrist over -40..40 deg
    # (the old point turned flexor past 15 deg of flexion).
    insertion: {body: hand,    point_mm: [10, 0, -15]}
    roots: {C6: 1, C7: 2, C8: 1}             # docs/profiles.md, "Root innervation"
  - name: pronator_quadratus
    label: "18"
    group: forearm_rotator
    l0_mm: 45                                        # Table 2
    F0_N: 78                                         # Table 2
    F0_scale: 1.2163                                 # fitted, group pronators
    origin:    {body: ulna,   point_mm: [200, 12, 9]}       # Table 2
    insertion: {body: radius, point_mm: [236, -5, 12]}      # Table 2
    roots: {C8: 1, T1: 2}                    # docs/profiles.md, "Root innervation"
  - name: flexor_digitorum_superficialis
    label: "19"
    group: hand
    l0_mm: 255                                       # CHANGED from 220: new points
    F0_N: 45                                         # Table 2
    F0_scale: 4.6401                                 # fitted, group wrist_flexors
    # CHANGED origin from (227, 11, 21), 53 mm above the elbow, which gave a 55 mm elbow
    # flexion moment arm: the medial epicondyle (common flexor origin), as 15.
    origin:    {body: humerus, point_mm: [275, 30, 3]}
    # CHANGED insertion from the dorsal radial side (5, -18, -6), which made it a wrist
    # extensor: the carpal tunnel, 20 mm distal of the wrist, 12 mm palmar. Flexor 14.5 mm at
    # neutral ([PR]: 14.8 mm).
    insertion: {body: hand,    point_mm: [20, 0, 12]}
    roots: {C7: 1, C8: 2, T1: 1}             # docs/profiles.md, "Root innervation"
  - name: flexor_carpi_radialis
    label: "20"
    group: wrist_flexor
    l0_mm: 235                                       # Table 2
    F0_N: 74                                         # CHANGED from 72: FCR [H05]
    F0_scale: 4.6401                                 # fitted, group wrist_flexors
    origin:    {body: humerus, point_mm: [275, 30, 3]}      # CHANGED: as 15, common flexor origin
    # CHANGED insertion from (3, 12, 5), on the ulnar side and 5 mm palmar: the base of the
    # second metacarpal is radial (y < 0) and the tendon runs 15 mm palmar in the trapezium
    # groove. Flexor 17 mm and radial deviator ([PR]: flexion 17.7 mm).
    insertion: {body: hand,    point_mm: [10, -12, 16]}
    roots: {C6: 1, C7: 2}                    # docs/profiles.md, "Root innervation"
  - name: supinator_brevis
    label: "21"
    group: forearm_rotator
    l0_mm: 50                                        # Table 2
    F0_N: 30                                         # Table 2
    F0_scale: 22.6067                                # fitted, group supinators
    origin:    {body: ulna,   point_mm: [-13, -27, -12]}    # Table 2
    insertion: {body: radius, point_mm: [28, 10, -10]}      # Table 2
    roots: {C5: 1, C6: 2}                    # docs/profiles.md, "Root innervation"
  - name: abductor_digiti_v
    label: "22"
    group: hand
    l0_mm: 140                                       # Table 2
    F0_N: 36                                         # Table 2
    F0_scale: 1                                      # not calibrated (no measurement moves it)
    origin:    {body: ulna, point_mm: [115, -15, -5]}       # Table 2
    insertion: {body: hand, point_mm: [10, -18, -7]}        # Table 2
    roots: {C8: 1, T1: 1}                    # docs/profiles.md, "Root innervation"
