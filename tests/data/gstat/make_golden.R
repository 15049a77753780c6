# Makes the golden files that tests/geostat/gstat_agreement_test.cpp compares against:
# global Ordinary Kriging by R's gstat (Debian r-cran-gstat) with fixed variogram models.
#   cd tests/data/gstat && Rscript make_golden.R
suppressMessages({ library(sp); library(gstat) })
fmt <- function(df) as.data.frame(lapply(df, function(col) sprintf("%.17g", col)))
set.seed(20261215)
n <- 60
pts <- data.frame(x = runif(n, 0, 150), y = runif(n, 0, 100))
pts$value <- 0.2 + 0.1 * sin(pts$x / 25) + 0.05 * cos(pts$y / 15) + rnorm(n, 0, 0.01)
write.csv(fmt(pts), "points.csv", row.names = FALSE, quote = FALSE)

# 30 x 20 cells of 5 m, origin (0, 0): centres at (i + 0.5) * 5.
grid <- expand.grid(x = (0:29 + 0.5) * 5, y = (0:19 + 0.5) * 5)
grid <- grid[order(grid$y, grid$x), ]
coordinates(pts) <- ~x + y
coordinates(grid) <- ~x + y

models <- list(
  spherical = vgm(psill = 0.006, model = "Sph", range = 60, nugget = 0),
  spherical_nugget = vgm(psill = 0.005, model = "Sph", range = 45, nugget = 0.0004),
  # Short against the 150 m field: most location pairs and cells are out of reach.
  spherical_short = vgm(psill = 0.006, model = "Sph", range = 18, nugget = 0.0001),
  exponential = vgm(psill = 0.006, model = "Exp", range = 20, nugget = 0.0002),
  gaussian = vgm(psill = 0.006, model = "Gau", range = 25, nugget = 0.0003),
  matern = vgm(psill = 0.006, model = "Mat", range = 15, nugget = 0.0002, kappa = 1.5),
  stable = vgm(psill = 0.006, model = "Exc", range = 20, nugget = 0.0002, kappa = 1.3)
)
for (name in names(models)) {
  k <- krige(value ~ 1, pts, grid, model = models[[name]], debug.level = 0)
  out <- data.frame(x = coordinates(k)[, 1], y = coordinates(k)[, 2],
                    estimate = k$var1.pred, variance = k$var1.var)
  write.csv(fmt(out), paste0("golden_", name, ".csv"), row.names = FALSE,
            quote = FALSE)
}
writeLines(c(sprintf("gstat %s, sp %s, %s", packageVersion("gstat"), packageVersion("sp"),
                     R.version.string)), "VERSIONS")
