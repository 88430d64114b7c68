set terminal pngcairo noenhanced size 900,560
set output out
set datafile separator ','
set xlabel 'coefficients per fragment (luma + 2 x 6 chroma)'
set ylabel 'CPU oracle microseconds per grass fragment'
set key top left
set grid
set title 'render time against pixels x coefficients (flat_top)'
set fit quiet
set fit logfile '/dev/null'
f(x) = a * x + b
fit f(x) 'scaling.csv' every ::1 using ($3+12):($6*1000/$4) via a, b
plot f(x) with lines dt 2 lc rgb 'black' title sprintf('fit: %.3f us + %.4f us per coefficient', b, a)
