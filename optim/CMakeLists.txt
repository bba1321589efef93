# optim/: design variables, objectives, back-ends (NLopt, Ipopt), journal.
# Depends on model/ only.
