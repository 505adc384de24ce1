import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import torch

# Batches here are tiny; one thread is as fast and keeps the shared machine quiet.
torch.set_num_threads(1)
