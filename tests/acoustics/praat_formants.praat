# Formants of a WAV by Praat's To Formant (burg); prints "F1 F2 F3" (Hz, median over the steady middle part).
# Usage: praat --run praat_formants.praat FILE.wav MAX_FORMANT_HZ
form Formants
  sentence wav_file
  real max_formant 5000
endform
sound = Read from file: wav_file$
duration = Get total duration
formant = To Formant (burg): 0, 5, max_formant, 0.025, 50
f1 = Get quantile: 1, 0.25 * duration, 0.75 * duration, "hertz", 0.5
f2 = Get quantile: 2, 0.25 * duration, 0.75 * duration, "hertz", 0.5
f3 = Get quantile: 3, 0.25 * duration, 0.75 * duration, "hertz", 0.5
writeInfoLine: fixed$(f1, 2), " ", fixed$(f2, 2), " ", fixed$(f3, 2)
