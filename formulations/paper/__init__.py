"""The paper itself: printed data (:mod:`.data`), the nine presets (:mod:`.presets`) and the
calibration of what it never states (:mod:`.calibration`)."""
