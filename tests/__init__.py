"""colornav's tests, one folder per package of colornav/ (a package, so equal file names in two
folders do not clash); shared fixtures are in conftest.py, shared helpers in tests/helpers/."""
