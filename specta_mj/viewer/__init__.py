"""Browser 3D viewer on viser: play rollouts, or drive the mechanism live (``specta view``).

Rendering (:mod:`.scene`, :mod:`.layout`, :mod:`.charts`) is kept apart from the loops that
own time (:mod:`.playback` for recorded rollouts, :mod:`.live` around the live
co-simulation of :mod:`.livesim`). :mod:`.source` turns a file into a model and a
:class:`Recording`. See ``docs/viewer.md``.
"""

from specta_mj.viewer.playback import Playback as Playback
from specta_mj.viewer.recording import Recording as Recording
from specta_mj.viewer.scene import SpectaScene as SpectaScene
from specta_mj.viewer.source import open_source as open_source
