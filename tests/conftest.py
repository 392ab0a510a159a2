import os
import tempfile

# Tests use a private disk cache unless the caller chose one, so that runs are independent of
# a user's cache but still share derivations within one session.
os.environ.setdefault("KINETICS_SYM_CACHE_DIR", os.path.join(tempfile.gettempdir(),
                                                             "kinetics_sym_test_cache"))
