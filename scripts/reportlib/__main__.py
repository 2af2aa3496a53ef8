"""`python3 -m reportlib DIR ...` (scripts/report runs this): see reportlib/page.py."""
import sys

from .page import main

sys.exit(main())
