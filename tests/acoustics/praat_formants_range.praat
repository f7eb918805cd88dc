# Formants of a WAV by Praat's To Formant (burg) between two times; prints "F1 F2 F3" (Hz, medians over [t0, t1]).
# Usage: praat --run praat_formants_range.praat FILE.wav MAX_FORMANT_HZ T0 T1
form Formants
  sentence wav_file
  real max_formant 5000
  real t0 0
  real t1 1
endform
sound = Read from file: wav_file$
formant = To Formant (burg): 0, 5, max_formant, 0.025, 50
f1 = Get quantile: 1, t0, t1, "hertz", 0.5
f2 = Get quantile: 2, t0, t1, "hertz", 0.5
f3 = Get quantile: 3, t0, t1, "hertz", 0.5
writeInfoLine: fixed$(f1, 2), " ", fixed$(f2, 2), " ", fixed$(f3, 2)
