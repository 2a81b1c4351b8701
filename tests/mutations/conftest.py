# The mutation audit is a script, not part of the suite: `python tests/mutations/run_audit.py`.
collect_ignore = ["run_audit.py"]
