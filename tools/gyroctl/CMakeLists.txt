# gyroctl: the surveyor's and admin's client (issues 5 and 7)
