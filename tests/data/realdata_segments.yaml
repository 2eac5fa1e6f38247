# Labelled segments of the shared real motion-capture recordings (MIMETIC_DATA_DIR/mocap).
# THE LABELS AND BOUNDARIES ARE OURS, NOT THE DATASET AUTHORS': HDM05, CMU and S2M publish no
# per-repetition labels for these takes. We found them from the marker trajectories themselves
# (a throwaway analysis, not kept): per frame, the hand (RFIN/LFIN) position relative to the
# shoulder midpoint (RSHO/LSHO), its lateral offset along the shoulder line and its height, and the
# distance between the two hands; local extrema of these (smoothed over 5 frames) are the bounds.
# Read by tests/learning/test_realdata_hmm.cpp, which checks every range against its file.
#
# Fields: file (relative to the data folder), class (one of `classes`), first and last frame
# (0-based, inclusive, at the file's own rate: 120 Hz for HDM05 and CMU, 100 Hz for S2M), note
# (how the bounds were found; "at A and B" means the extremum frames that bound the cycle, the
# segment is A .. B-1 so that consecutive cycles do not share a frame).
#
# Classes and what a segment is:
#   wave_right_small  HDM05 10.5-13.5 s: right hand at shoulder height, small fast side-to-side
#                     wave (~2.4 Hz); one cycle from the hand's most medial point to the next.
#   wave_right        HDM05 15-18.5 s: right hand above the shoulder, large "bye-bye" wave
#                     (~1.3 Hz, ~65 cm sweep); one cycle, medial point to medial point.
#   wave_left_small   HDM05 19.7-21.8 s: the left-hand counterpart of wave_right_small (~2.6 Hz).
#   wave_left         HDM05 23.5-27.3 s: the left-hand counterpart of wave_right (~1.3 Hz).
#   clap_overhead     HDM05 28.5-32.6 s: both arms swing from the sides up over the head, the hands
#                     meet there twice, the arms come down again (~0.9 Hz); one swing each.
#   clap_chest        HDM05 34.7-39.1 s: fast clapping in front of the chest (~3.5 Hz); one clap
#                     from hands apart to hands apart. The last cycles speed up (to ~5 Hz, into the
#                     knee dip) and are left out: bounds stop at 4689.
#   clap_above_head   HDM05 41.8-45.8 s: clapping with the hands kept above the head (~2 Hz); one
#                     clap, hands apart to hands apart.
#   punch_right       CMU 02_05 0.75-13.8 s: right-arm punches/strikes (~0.7 Hz); one punch from
#                     the retracted hand to the next retraction. The stance lowers in the last ones.
#   reach_lift        S2M: the seated right-arm reach (rest, up to the box, lift it to the higher
#                     shelf, back to rest). There is ONE take with ONE reach, so this is one
#                     segment: there is no second exemplar to hold out, and splitting the reach into
#                     phases would make classes that are one exemplar each, not repetitions. The
#                     file also has no head or left-arm markers (only its pelvis, trunk and right
#                     arm map onto the marker set): 33 of the 67 feature elements are never
#                     observed, so no model can be trained over the 67-D feature from it (a
#                     dimension with no observation is an error), and it is another subject,
#                     seated, with another marker protocol. The test validates the segment and its
#                     features; it is not a recognition class.
schema: mimetic-realdata-segments/1
classes: [wave_right_small, wave_right, wave_left_small, wave_left, clap_overhead, clap_chest,
          clap_above_head, punch_right, reach_lift]
segments:
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_right_small, first: 1349, last: 1398,
     note: "right hand most medial at 1349 and 1399 (11.24-11.66 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_right_small, first: 1399, last: 1445,
     note: "right hand most medial at 1399 and 1446 (11.66-12.05 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_right_small, first: 1446, last: 1492,
     note: "right hand most medial at 1446 and 1493 (12.05-12.44 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_right_small, first: 1493, last: 1542,
     note: "right hand most medial at 1493 and 1543 (12.44-12.86 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_right_small, first: 1543, last: 1595,
     note: "right hand most medial at 1543 and 1596 (12.86-13.30 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_right, first: 1836, last: 1928,
     note: "right hand most medial at 1836 and 1929 (15.30-16.07 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_right, first: 1929, last: 2014,
     note: "right hand most medial at 1929 and 2015 (16.07-16.79 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_right, first: 2015, last: 2103,
     note: "right hand most medial at 2015 and 2104 (16.79-17.53 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_right, first: 2104, last: 2197,
     note: "right hand most medial at 2104 and 2198 (17.53-18.32 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_left_small, first: 2397, last: 2443,
     note: "left hand most medial at 2397 and 2444 (19.98-20.37 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_left_small, first: 2444, last: 2488,
     note: "left hand most medial at 2444 and 2489 (20.37-20.74 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_left_small, first: 2489, last: 2532,
     note: "left hand most medial at 2489 and 2533 (20.74-21.11 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_left_small, first: 2533, last: 2576,
     note: "left hand most medial at 2533 and 2577 (21.11-21.48 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_left, first: 2847, last: 2941,
     note: "left hand most medial at 2847 and 2942 (23.73-24.52 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_left, first: 2942, last: 3034,
     note: "left hand most medial at 2942 and 3035 (24.52-25.29 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_left, first: 3035, last: 3129,
     note: "left hand most medial at 3035 and 3130 (25.29-26.08 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: wave_left, first: 3130, last: 3226,
     note: "left hand most medial at 3130 and 3227 (26.08-26.89 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_overhead, first: 3420, last: 3528,
     note: "start: hands farthest apart (1.57 m, arms level, rising from T-pose) at 3420; end: arms lowest at 3529 (2 claps overhead at 3452, 3483)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_overhead, first: 3529, last: 3656,
     note: "arms lowest at 3529 and 3657 (2 claps overhead at 3580, 3610)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_overhead, first: 3657, last: 3788,
     note: "arms lowest at 3657 and 3789 (2 claps overhead at 3708, 3738)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_overhead, first: 3789, last: 3915,
     note: "start: arms lowest at 3789; end: hands farthest apart (1.47 m) at 3915 on the way down (clap at 3864)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4173, last: 4207,
     note: "hands farthest apart at 4173 and 4208 (34.77-35.07 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4208, last: 4241,
     note: "hands farthest apart at 4208 and 4242 (35.07-35.35 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4242, last: 4273,
     note: "hands farthest apart at 4242 and 4274 (35.35-35.62 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4274, last: 4305,
     note: "hands farthest apart at 4274 and 4306 (35.62-35.88 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4306, last: 4338,
     note: "hands farthest apart at 4306 and 4339 (35.88-36.16 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4339, last: 4374,
     note: "hands farthest apart at 4339 and 4375 (36.16-36.46 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4375, last: 4414,
     note: "hands farthest apart at 4375 and 4415 (36.46-36.79 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4415, last: 4450,
     note: "hands farthest apart at 4415 and 4451 (36.79-37.09 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4451, last: 4487,
     note: "hands farthest apart at 4451 and 4488 (37.09-37.40 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4488, last: 4522,
     note: "hands farthest apart at 4488 and 4523 (37.40-37.69 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4523, last: 4560,
     note: "hands farthest apart at 4523 and 4561 (37.69-38.01 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4561, last: 4594,
     note: "hands farthest apart at 4561 and 4595 (38.01-38.29 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4595, last: 4627,
     note: "hands farthest apart at 4595 and 4628 (38.29-38.57 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4628, last: 4659,
     note: "hands farthest apart at 4628 and 4660 (38.57-38.83 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_chest, first: 4660, last: 4688,
     note: "hands farthest apart at 4660 and 4689 (38.83-39.08 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_above_head, first: 5020, last: 5060,
     note: "hands farthest apart at 5020 and 5061 (41.83-42.17 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_above_head, first: 5061, last: 5116,
     note: "hands farthest apart at 5061 and 5117 (42.17-42.64 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_above_head, first: 5117, last: 5174,
     note: "hands farthest apart at 5117 and 5175 (42.64-43.12 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_above_head, first: 5175, last: 5237,
     note: "hands farthest apart at 5175 and 5238 (43.12-43.65 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_above_head, first: 5238, last: 5305,
     note: "hands farthest apart at 5238 and 5306 (43.65-44.22 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_above_head, first: 5306, last: 5374,
     note: "hands farthest apart at 5306 and 5375 (44.22-44.79 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_above_head, first: 5375, last: 5437,
     note: "hands farthest apart at 5375 and 5438 (44.79-45.32 s)"}
  - {file: mocap/hdm05_bd_05-01_01_wave_clap.c3d, class: clap_above_head, first: 5438, last: 5501,
     note: "hands farthest apart at 5438 and 5502 (45.32-45.85 s)"}
  - {file: mocap/cmu_02_05_punch_strike.c3d, class: punch_right, first: 90, last: 260,
     note: "right hand least forward (retracted) at 90 and 261 (0.75-2.17 s)"}
  - {file: mocap/cmu_02_05_punch_strike.c3d, class: punch_right, first: 261, last: 437,
     note: "right hand least forward (retracted) at 261 and 438 (2.17-3.65 s)"}
  - {file: mocap/cmu_02_05_punch_strike.c3d, class: punch_right, first: 438, last: 608,
     note: "right hand least forward (retracted) at 438 and 609 (3.65-5.08 s)"}
  - {file: mocap/cmu_02_05_punch_strike.c3d, class: punch_right, first: 609, last: 781,
     note: "right hand least forward (retracted) at 609 and 782 (5.08-6.52 s)"}
  - {file: mocap/cmu_02_05_punch_strike.c3d, class: punch_right, first: 782, last: 954,
     note: "right hand least forward (retracted) at 782 and 955 (6.52-7.96 s)"}
  - {file: mocap/cmu_02_05_punch_strike.c3d, class: punch_right, first: 955, last: 1128,
     note: "right hand least forward (retracted) at 955 and 1129 (7.96-9.41 s)"}
  - {file: mocap/cmu_02_05_punch_strike.c3d, class: punch_right, first: 1129, last: 1311,
     note: "right hand least forward (retracted) at 1129 and 1312 (9.41-10.93 s)"}
  - {file: mocap/cmu_02_05_punch_strike.c3d, class: punch_right, first: 1312, last: 1495,
     note: "right hand least forward (retracted) at 1312 and 1496 (10.93-12.47 s)"}
  - {file: mocap/cmu_02_05_punch_strike.c3d, class: punch_right, first: 1496, last: 1661,
     note: "right hand least forward (retracted) at 1496 and 1662 (12.47-13.85 s)"}
  - {file: mocap/s2m_upperlimb_boxlift_emg.c3d, class: reach_lift, first: 45, last: 509,
     note: "the whole reach: right hand leaves rest (height 0.10 m) at 45, up to the box (0.76 m) by 115, holds 130-190, lifts it to the upper shelf (0.99 m) at 300-310, holds, back at rest (0.06 m) by 510; at 100 Hz"}
