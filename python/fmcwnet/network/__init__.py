"""The network, end to end (docs/network.md): simulated network recordings
(:mod:`.simulate`), every radar's frames -> plots -> north calibration -> one fused air picture
(:mod:`.pipeline`), fusion with Stone Soup (:mod:`.fusion`), registration of the norths on the
other targets (:mod:`.registration`) and the scoring against the truth (:mod:`.scoring`). Stone Soup, h5py and matplotlib are imported only when used."""

from .fusion import TRACKS_COLUMNS, Corrections, FusedTracks, FusionOptions, fuse
from .registration import Registration, RegistrationOptions, register_on_targets
from .scoring import TrackScore, TruthTrack, score_tracks

__all__ = ["FusionOptions", "Corrections", "FusedTracks", "fuse", "TRACKS_COLUMNS", "TruthTrack", "TrackScore",
           "score_tracks", "Registration", "RegistrationOptions", "register_on_targets"]
