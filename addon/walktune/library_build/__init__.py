"""Building and checking gait libraries from MoCap (bpy-free).

- ``cycle_screen``: which gait cycles of a clip are plain walking (no stairs, step-overs or turns),
  from the native gait analysis alone, before anything is tuned.
- ``default_build``: ``walktune library build-default``: tune every usable cycle of every clip of a
  folder, warm-started from one shared reference set so neighbouring samples are consistent, drop
  poor fits, and make the library document and its log.
- ``leave_one_out``: ``walktune library validate``: whole clips or subjects left out and each fold's
  library rebuilt, the left-out cycles scored at their measured sites against their own sets and two
  baselines; or each sample interpolated from the others (``--by sample``).
- ``clip_cache``: finds a sample's clip (as given or by name in MoCap folders) and prepares it once.
"""
