import sys
from pathlib import Path

# the exact reference is a test utility, imported by name from the tests
sys.path.insert(0, str(Path(__file__).parent))
