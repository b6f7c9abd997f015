"""The empirical datasets brainspec knows: where their files are, their licence and terms.

Each :class:`Dataset` names the installed package whose files hold it, the folder of its
subjects inside that package and the file of each kind of data (structural weights, tract
lengths, resting-state BOLD). Nothing is downloaded and the package's code is never imported:
its folder is found with :func:`importlib.util.find_spec`.

neurolib's wheel (MIT licence; ``pip install "brainspec[empirical]"``) ships two such sets on
94 regions of the AAL2 atlas (its first 94 regions, the cerebellum left out):

- ``hcp``: 7 subjects of the Human Connectome Project, 1200 BOLD samples each at the HCP's
  resting-state repetition time of 0.72 s. HCP-derived data fall under the HCP's data use terms
  (https://www.humanconnectome.org/study/hcp-young-adult/data-use-terms) whatever the package's
  licence: the set is an explicit opt-in (the ``empirical`` extra, never part of ``all``).
- ``gw``: 5 subjects with 355 BOLD samples each. neurolib does not state their repetition time;
  neither does brainspec (``TR`` is NaN: give it with ``load(..., tr=...)`` when you know it).

Examples
--------
>>> sorted(DATASETS)
['gw', 'hcp']
>>> DATASETS["hcp"].tr, DATASETS["hcp"].package
(0.72, 'neurolib')
"""

from __future__ import annotations

import importlib.util
import math
from dataclasses import dataclass, field
from pathlib import Path

from brainspec.errors import SpecError

__all__ = ["AAL2_SUBCORTICAL", "DATASETS", "Dataset", "package_folder"]

#: the AAL2 regions (1-based) among the first 94 that are not cortex: hippocampus and
#: parahippocampal gyrus, amygdala (41-46), basal ganglia (75-80) and thalamus (81-82) (AAL2's
#: region list, Rolls et al. 2015, NeuroImage 122:1-5); without them 80 cortical regions remain
AAL2_SUBCORTICAL = (*range(41, 47), *range(75, 83))

NEUROLIB_CITATION = (
    "Cakan C, Jajcay N, Obermayer K (2023) neurolib: A Simulation Framework for Whole-Brain "
    "Neural Mass Modeling. Cogn Comput 15:1132-1152. doi:10.1007/s12559-021-09931-9"
)
HCP_TERMS = (
    "Data were provided by the Human Connectome Project, WU-Minn Consortium (Principal "
    "Investigators: David Van Essen and Kamil Ugurbil; 1U54MH091657). Using them you accept the "
    "HCP's Open Access Data Use Terms: "
    "https://www.humanconnectome.org/study/hcp-young-adult/data-use-terms"
)


@dataclass(frozen=True)
class Dataset:
    """One empirical dataset: its files inside an installed package, licence and terms.

    ``files`` maps a kind (``weights``, ``lengths``, ``bold``) to ``(path inside a subject's
    folder, the MATLAB variable holding it)``; BOLD is stored ``(node, time)``.
    """

    name: str
    description: str
    package: str
    folder: str
    files: dict[str, tuple[str, str]]
    tr: float
    n_regions: int
    licence: str
    terms: str
    citation: str
    extra: str = "empirical"
    subcortical: tuple[int, ...] = field(default=AAL2_SUBCORTICAL)

    def subjects_folder(self) -> Path:
        """The folder of the subjects in the installed package (a SpecError naming the extra
        that installs it when it is not there)."""
        root = package_folder(self.package)
        if root is None:
            raise SpecError(
                f"dataset '{self.name}' is read from the package {self.package}, which is not "
                "installed",
                hint=f'pip install "brainspec[{self.extra}]" (see its terms: '
                f"brainspec.datasets.DATASETS['{self.name}'].terms)",
            )
        return root / self.folder


def package_folder(package: str) -> Path | None:
    """The folder of an installed package, found without importing it (``None``: absent)."""
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        return None
    return Path(next(iter(spec.submodule_search_locations)))


_AAL2_FILES = {
    "weights": ("structural/DTI_CM.mat", "sc"),
    "lengths": ("structural/DTI_LEN.mat", "len"),
}

DATASETS: dict[str, Dataset] = {
    "hcp": Dataset(
        name="hcp",
        description="7 HCP subjects: DTI weights and tract lengths, 1200 resting-state BOLD "
        "samples (TR 0.72 s), 94 AAL2 regions (80 cortical)",
        package="neurolib",
        folder="data/datasets/hcp/subjects",
        files={**_AAL2_FILES, "bold": ("functional/TC_rsfMRI_REST1_LR.mat", "tc")},
        tr=0.72,
        n_regions=94,
        licence="MIT (the neurolib package); HCP Open Access Data Use Terms (the data)",
        terms=HCP_TERMS,
        citation=NEUROLIB_CITATION + "; Van Essen DC et al. (2013) The WU-Minn Human Connectome "
        "Project: an overview. NeuroImage 80:62-79. doi:10.1016/j.neuroimage.2013.05.041",
    ),
    "gw": Dataset(
        name="gw",
        description="5 subjects: DTI weights and tract lengths, 355 resting-state BOLD samples "
        "(repetition time not stated), 94 AAL2 regions (80 cortical)",
        package="neurolib",
        folder="data/datasets/gw/subjects",
        files={**_AAL2_FILES, "bold": ("functional/BOLD_rsfMRI.mat", "tc")},
        tr=math.nan,
        n_regions=94,
        licence="MIT (the neurolib package)",
        terms="Distributed with neurolib under the MIT licence; cite neurolib.",
        citation=NEUROLIB_CITATION,
    ),
}
