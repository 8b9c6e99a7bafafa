# Strength calibration of the corrected model (engine/models/corrected.yaml) to published
# maximal voluntary isometric joint torques of healthy adult men. Run it with
#
#     armsweep calibrate engine/models/calibration/healthy-male.yaml
#
# which fits one factor per functional group (below) to the measurements marked `use: fit`
# and reports every measurement, fitted and held out (docs/validation.md §4 shows the result;
# the factors are the F0_scale values of corrected.yaml, and `armsweep calibrate --check`
# verifies that they are the fit's). Format: docs/calibration.md.
#
# What the numbers are. Every mean and SD is the source's, in N m, for men; where a source
# gives no SD, `sd_assumed` says so and the SD is 25 % of the mean, the median coefficient of
# variation of the sources below that give one (Tsunoda 26 %, Delp 17-30 %, the IR/ER curves
# 29-39 %, Holzbaur's men 10-15 %). Postures are the sources' where stated; `posture_note` says
# what was assumed. Each torque is the model's joint strength (docs/strength.md) with every
# other joint held by the fixture, gravity off.
#
# Which data are fitted. The model is calibrated for steering: the measurements at joint angles
# inside the range the default turn spans (shoulder flexion 21-66 deg, elbow flexion 35-79
# deg; docs/validation.md §4) are fitted; those outside it, and the second source of an action
# already fitted, are held out and reported, not tuned.
#
# Sources:
#   [KC]  "Dynamic shoulder flexion strength for use in occupational risk analysis and clinical
#         assessment" (KIN-COM dynamometer, 26 men, seated upright); abstract at
#         discovery.researcher.life/article/.../b47a5faff0d03305b1b2502dd9eae97c. Static
#         flexion 89.9 N m at 0 deg and 68.6 N m at 45 deg; no SD in the abstract.
#   [Ts93] Tsunoda, O'Hagan, Sale, MacDougall (1993), Eur. J. Appl. Physiol. 66:235-239:
#         elbow flexion in 18 untrained men, peak 69.5 N m (SE 4.3, so SD 18.2) at 60 deg of
#         flexion, 20 % lower at about 105 deg.
#   [Ho07] Holzbaur, Delp, Gold, Murray (2007), J. Biomech. 40:2442-2449: isometric moments of
#         young adults; the men's means and SDs as compiled in a public research note (not
#         checked against the paper; their mixed-sex shoulder adduction, 67.9 N m, is the
#         abstract's).
#   [IRER] "Strength curve comparisons between gender for shoulder internal and external
#         rotation" (15 men; upper arm in the anatomical position, elbow flexed 90 deg,
#         forearm neutral; maximum internal rotation 54.6 +- 16.0 N m at 30 deg of external
#         rotation, maximum external rotation 39.6 +- 15.5 N m at 45 deg of internal rotation);
#         abstract at discovery.researcher.life/article/.../b19f5e169dd83709a50b93307180f085.
#   [OG02] "Upper-limb surface electromyography at maximum supination and pronation torques:
#         the effect of elbow and forearm angle", J. Electromyogr. Kinesiol. 12 (2002)
#         275-285 (24 men): largest mean supination 16.2 N m with the forearm 75 % prone,
#         largest mean pronation 13.1 N m with the forearm neutral and the elbow flexed 45 deg.
#   [De96] Delp, Grierson, Buchanan (1996), J. Biomech. 29:1371-1375 (10 men; shoulder
#         abducted 90 deg, elbow flexed 90 deg): flexion 12.2 +- 3.7 (peak at 40 deg of
#         flexion), extension 7.1 +- 2.1, radial deviation 11.0 +- 2.0, ulnar deviation
#         9.5 +- 2.2 N m.
#   [H05], [S16], [MA22]: the peak-force sources of engine/models/corrected.yaml (its header).
#   [Ca85] "Isokinetic testing of shoulder strength: normal values", Arch. Phys. Med. Rehabil.
#         66 (1985) 384-386 (31 volunteers): extension stronger than flexion by 5:4.

calibration: healthy-male
description: >-
  Maximal isometric joint torques of healthy adult men, shoulder, elbow, forearm and wrist.
model: corrected
regularization: 0.01
# A group's factor may range from half the smaller to twice the larger of the published sums
# of its muscles' peak forces, relative to the model's F0_N (the published values themselves
# differ by 1.1-14 times between the two models cited; docs/validation.md §4 shows which
# groups end at a bound).
factor_range: 2

groups:
  - name: shoulder_elevators
    muscles: [deltoid, supraspinatus, coracobrachialis]
    # [S16] DELT1 + DELT2, [H05] SUPSP and CORB | [MA22] DELT1 + DELT2 + SUPSP + CORB
    published_F0_N: [3052.7, 2630.9]
  - name: shoulder_depressors
    muscles: [latissimus_dorsi, pectoralis_major]
    # [H05] LAT1-3 + PECM1-3 | [MA22] LAT1-3 + TMAJ + PECM1-3
    published_F0_N: [2329.0, 2662.7]
  - name: external_rotators
    muscles: [infraspinatus]
    # [H05] INFSP | [MA22] INFSP + TMIN
    published_F0_N: [1210.0, 2689.7]
  - name: internal_rotators
    muscles: [subscapularis]
    # [MA22] SUBSC (no second source at hand: the same value twice)
    published_F0_N: [1174.3, 1174.3]
  - name: elbow_flexors
    muscles: [biceps_brachii_long, biceps_brachii_short, brachialis, brachioradialis]
    # [H05] BIClong + BICshort + BRA + BRD | [MA22] the same four
    published_F0_N: [2308.5, 2133.8]
  - name: elbow_extensors
    muscles: [triceps_brachii_lat_med, triceps_brachii_long, anconeus]
    # [H05] TRIlat + TRImed + TRIlong + ANC | [MA22] the same
    published_F0_N: [2397.1, 2276.1]
  - name: pronators
    muscles: [pronator_teres, pronator_quadratus]
    # [H05] PT + Table 2's pronator quadratus | [MA22] PT + PQ
    published_F0_N: [644.2, 841.9]
  - name: supinators
    muscles: [supinator_brevis]
    # Table 2 | [MA22] SUP
    published_F0_N: [30.0, 339.1]
  - name: wrist_flexors
    muscles: [flexor_carpi_ulnaris, flexor_carpi_radialis, flexor_digitorum_superficialis]
    # Table 2 FCU and FDS, [H05] FCR | [MA22] FCU + FCR + FDS2-5
    published_F0_N: [170.0, 1555.5]
  - name: wrist_extensors
    muscles: [extensor_carpi_radialis, extensor_carpi_ulnaris, extensor_digitorum]
    # [MA22] ECRL + ECRB, [H05] ECU, Table 2 ED | [MA22] ECRL + ECRB + ECU + EDC2-5
    published_F0_N: [728.7, 1174.2]

measurements:
  # --- fitted: inside the driving range
  - id: shoulder_flexion_45
    action: shoulder_flexion
    pose_deg: {shoulder_flexion: 45, elbow_flexion: 0, pronation: 90}
    posture_note: elbow extended and forearm neutral assumed
    mean_Nm: 68.6
    sd_Nm: 17.2
    sd_assumed: true
    n: 26
    source: KC
    use: fit
  - id: shoulder_abduction_60
    action: shoulder_abduction
    pose_deg: {shoulder_abduction: 60, elbow_flexion: 0, pronation: 90}
    mean_Nm: 74.4
    sd_Nm: 10.8
    source: Ho07
    use: fit
  - id: shoulder_adduction_60
    action: shoulder_adduction
    pose_deg: {shoulder_abduction: 60, elbow_flexion: 0, pronation: 90}
    mean_Nm: 93.7
    sd_Nm: 11.3
    source: Ho07
    use: fit
  - id: shoulder_internal_rotation
    action: shoulder_internal_rotation
    pose_deg: {external_rotation: 30, elbow_flexion: 90, pronation: 90}
    mean_Nm: 54.6
    sd_Nm: 16.0
    n: 15
    source: IRER
    use: fit
  - id: shoulder_external_rotation
    action: shoulder_external_rotation
    pose_deg: {external_rotation: -45, elbow_flexion: 90, pronation: 90}
    mean_Nm: 39.6
    sd_Nm: 15.5
    n: 15
    source: IRER
    use: fit
  - id: elbow_flexion_60
    action: elbow_flexion
    pose_deg: {elbow_flexion: 60, pronation: 0}
    posture_note: forearm supinated assumed (not in the abstract)
    mean_Nm: 69.5
    sd_Nm: 18.2
    n: 18
    source: Ts93
    use: fit
  - id: elbow_extension_90
    action: elbow_extension
    pose_deg: {elbow_flexion: 90, pronation: 0}
    mean_Nm: 60.5
    sd_Nm: 6.2
    source: Ho07
    use: fit
  - id: pronation_neutral
    action: pronation
    pose_deg: {elbow_flexion: 45, pronation: 90}
    mean_Nm: 13.1
    sd_Nm: 3.3
    sd_assumed: true
    n: 24
    source: OG02
    use: fit
  - id: supination_75_prone
    action: supination
    pose_deg: {elbow_flexion: 90, pronation: 135}
    posture_note: elbow flexed 90 deg assumed (the source sweeps four elbow angles)
    mean_Nm: 16.2
    sd_Nm: 4.1
    sd_assumed: true
    n: 24
    source: OG02
    use: fit
  - id: wrist_flexion_40
    action: wrist_flexion
    pose_deg: {shoulder_abduction: 90, elbow_flexion: 90, pronation: 180, wrist_flexion: 40}
    posture_note: forearm pronated assumed
    mean_Nm: 12.2
    sd_Nm: 3.7
    n: 10
    source: De96
    use: fit
  - id: wrist_extension
    action: wrist_extension
    pose_deg: {shoulder_abduction: 90, elbow_flexion: 90, pronation: 180}
    posture_note: forearm pronated assumed; the source finds it about constant from 30 deg of flexion to 70 deg of extension
    mean_Nm: 7.1
    sd_Nm: 2.1
    n: 10
    source: De96
    use: fit
  - id: wrist_radial_deviation
    action: wrist_radial_deviation
    pose_deg: {shoulder_abduction: 90, elbow_flexion: 90, pronation: 180}
    posture_note: forearm pronated and wrist neutral assumed (the peak's angle is not in the abstract)
    mean_Nm: 11.0
    sd_Nm: 2.0
    n: 10
    source: De96
    use: fit
  - id: wrist_ulnar_deviation
    action: wrist_ulnar_deviation
    pose_deg: {shoulder_abduction: 90, elbow_flexion: 90, pronation: 180}
    posture_note: forearm pronated and wrist neutral assumed
    mean_Nm: 9.5
    sd_Nm: 2.2
    n: 10
    source: De96
    use: fit

  # --- held out: outside the driving range, or a second source
  - id: shoulder_flexion_0
    action: shoulder_flexion
    pose_deg: {elbow_flexion: 0, pronation: 90}
    posture_note: arm hanging (outside the driving range, 21-66 deg)
    mean_Nm: 89.9
    sd_Nm: 22.5
    sd_assumed: true
    n: 26
    source: KC
    use: holdout
  - id: shoulder_extension_0
    action: shoulder_extension
    pose_deg: {elbow_flexion: 0, pronation: 90}
    posture_note: derived, 5/4 of [KC]'s 89.9 N m flexion by [Ca85]'s isokinetic ratio
    mean_Nm: 112.4
    sd_Nm: 28.1
    sd_assumed: true
    n: 31
    source: Ca85
    use: holdout
  - id: elbow_flexion_90
    action: elbow_flexion
    pose_deg: {elbow_flexion: 90, pronation: 0}
    mean_Nm: 79.5
    sd_Nm: 8.1
    source: Ho07
    use: holdout
  - id: elbow_flexion_105
    action: elbow_flexion
    pose_deg: {elbow_flexion: 105, pronation: 0}
    posture_note: derived, 20 % below [Ts93]'s peak (outside the driving range, 35-79 deg)
    mean_Nm: 55.6
    sd_Nm: 14.6
    n: 18
    source: Ts93
    use: holdout
