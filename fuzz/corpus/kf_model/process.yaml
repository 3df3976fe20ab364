model: "RW(gamma2=0.5)+WN(sigma2=2)"
rate: 1
