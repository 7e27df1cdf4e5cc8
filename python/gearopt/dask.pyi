"""Type stubs of gearopt.dask."""
import os
from typing import Any, List, Tuple, Union

import pandas as pd

from . import Pair, Relief

def chunks(n: int, chunk_size: int) -> List[Tuple[int, int]]: ...
def sweep(client: Any, config: Union[str, os.PathLike, Pair], relief: Relief = ..., chunk_size: int = ...,
          torque_range: Any = ..., speed: Any = ..., speed_range: Any = ..., **dynamic: Any) -> pd.DataFrame: ...
def tolerance(client: Any, config: Union[str, os.PathLike, Pair], relief: Relief = ..., amount_tolerance: Any = ...,
              length_tolerance: Any = ..., draws: int = ..., seed: int = ..., chunk_size: int = ...,
              torque_range: Any = ..., speed: Any = ..., speed_range: Any = ..., **dynamic: Any) -> pd.DataFrame: ...
