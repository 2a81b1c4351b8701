import sys

from gearstudy.report import main

sys.exit(main())
