"""The mechanics of the push: stage 3 (eqs. 10–16), stage 2 (eqs. 2–7), friction (eq. 17)."""
