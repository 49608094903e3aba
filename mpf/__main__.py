import sys

from mpf.cli import main

sys.exit(main())
