# The x axis of an iteration-duration plot: iterations are whole numbers, so its tics are too
# (gnuplot's own tics label 1, 1.5, 2, 2.5, 3 for three iterations): every iteration up to ten
# of them, else a whole step giving about ten tics, and half an iteration of margin at each end
# so that the first and last points are off the frame. The training scripts' plots use it:
#   set datafile separator ","
#   call "examples/iteration_axis.gnuplot" "summary.csv"
# (ARG1: a CSV whose first column is the iteration, as `dyson run --summary` writes it).
stats ARG1 using 1 nooutput
iteration_span = STATS_max - STATS_min
set xrange [STATS_min - 0.5 : STATS_max + 0.5]
iteration_step = iteration_span <= 10 ? 1 : ceil(iteration_span / 10.0)
set xtics iteration_step
