"""The network, end to end (docs/network.md): simulated network recordings
(:mod:`.simulate`), every radar's frames -> plots -> north calibration -> one fused air picture
(:mod:`.pipeline`), fusion with Stone Soup (:mod:`.fusion`) and its scoring against the truth
(:mod:`.scoring`). Stone Soup, h5py and matplotlib are imported only when used."""

from .fusion import TRACKS_COLUMNS, Corrections, FusedTracks, FusionOptions, fuse
from .scoring import TrackScore, TruthTrack, score_tracks

__all__ = ["FusionOptions", "Corrections", "FusedTracks", "fuse", "TRACKS_COLUMNS", "TruthTrack", "TrackScore",
           "score_tracks"]
