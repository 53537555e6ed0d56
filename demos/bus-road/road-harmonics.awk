# road-harmonics.awk — the [input road] amplitudes and phases of bus-road.ini: a road profile
# that repeats every L metres, as K harmonics of wavelengths L/k (k = 1..K) with the ISO 8608
# displacement PSD Gd(n) = G0 (n0/n)^2, n0 = 0.1 cycle/m, n = k/L:
#   A_k = sqrt(2 Gd(n_k) dn), dn = 1/L   (so the profile's variance is the PSD's integral)
# and phases uniform in [0, 2 pi) from the MINSTD generator x <- 16807 x mod (2^31 - 1), which
# every awk computes exactly (the products stay below 2^53).
#   awk -f road-harmonics.awk [-v K=50 -v L=100 -v G0=1.6e-3 -v seed=2631]
BEGIN {
    if (K == "") K = 50
    if (L == "") L = 100
    if (G0 == "") G0 = 1.6e-3
    if (seed == "") seed = 2631
    pi = atan2(0, -1)
    x = seed
    for (k = 1; k <= K; k++) {
        n = k / L
        a[k] = sprintf("%.4e", sqrt(2 * G0 * (0.1 / n) ^ 2 / L))
        x = (16807 * x) % 2147483647
        p[k] = sprintf("%.4f", 2 * pi * x / 2147483647)
    }
    printf "amplitudes ="
    for (k = 1; k <= K; k++)
        printf "%s%s%s", (k % 8 == 1 && k > 1) ? "\n    " : " ", a[k], k < K ? "," : "\n"
    printf "phases ="
    for (k = 1; k <= K; k++)
        printf "%s%s%s", (k % 10 == 1 && k > 1) ? "\n    " : " ", p[k], k < K ? "," : "\n"
}
