# The hardware bridge (DESIGN §6) arrives with a later issue.
