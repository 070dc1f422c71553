"""Browser 3D viewer on viser: play rollouts, or drive the mechanism live.

Rendering (:mod:`.scene`, :mod:`.charts`) is kept apart from the loops that own time
(:mod:`.playback` for recorded rollouts, :mod:`.live` for the co-simulation).
"""

from specta_mj.viewer.recording import Recording as Recording
from specta_mj.viewer.scene import SpectaScene as SpectaScene
