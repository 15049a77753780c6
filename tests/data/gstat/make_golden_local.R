# Makes the golden files that tests/geostat/local_kriging_test.cpp compares against: local
# (moving-neighbourhood) Ordinary Kriging by R's gstat, krige(..., nmax = , maxdist = ), with
# fixed variogram models. Needs Debian's r-cran-gstat (not installed by the project's setup:
# only regenerating these files needs it).
#   cd tests/data/gstat && Rscript make_golden_local.R
suppressMessages({ library(sp); library(gstat) })
fmt <- function(df) as.data.frame(lapply(df, function(col) sprintf("%.17g", col)))
set.seed(20261224)
n <- 500
pts <- data.frame(x = runif(n, 0, 150), y = runif(n, 0, 100))
# A hole in the north-east corner: with a short maxdist its cells have no neighbour (NA).
pts <- pts[!(pts$x > 115 & pts$y > 70), ]
pts$value <- 0.2 + 0.1 * sin(pts$x / 25) + 0.05 * cos(pts$y / 15) + rnorm(nrow(pts), 0, 0.01)
write.csv(fmt(pts), "local_points.csv", row.names = FALSE, quote = FALSE)

grid <- expand.grid(x = (0:29 + 0.5) * 5, y = (0:19 + 0.5) * 5)
grid <- grid[order(grid$y, grid$x), ]
coordinates(pts) <- ~x + y
coordinates(grid) <- ~x + y

cases <- list(
  spherical_nmax16 = list(model = vgm(psill = 0.006, model = "Sph", range = 60, nugget = 0),
                          nmax = 16, maxdist = Inf),
  spherical_nugget_nmax8_maxdist9 = list(
    model = vgm(psill = 0.005, model = "Sph", range = 45, nugget = 0.0004),
    nmax = 8, maxdist = 9),
  exponential_nmax24_maxdist35 = list(
    model = vgm(psill = 0.006, model = "Exp", range = 20, nugget = 0.0002),
    nmax = 24, maxdist = 35),
  gaussian_nmax32 = list(model = vgm(psill = 0.006, model = "Gau", range = 25, nugget = 0.0003),
                         nmax = 32, maxdist = Inf),
  matern_nmax12 = list(model = vgm(psill = 0.006, model = "Mat", range = 15, nugget = 0.0002,
                                   kappa = 1.5), nmax = 12, maxdist = Inf)
)
for (name in names(cases)) {
  case <- cases[[name]]
  k <- krige(value ~ 1, pts, grid, model = case$model, nmax = case$nmax,
             maxdist = case$maxdist, debug.level = 0)
  out <- data.frame(x = coordinates(k)[, 1], y = coordinates(k)[, 2],
                    estimate = k$var1.pred, variance = k$var1.var)
  write.csv(fmt(out), paste0("golden_local_", name, ".csv"), row.names = FALSE,
            quote = FALSE)
}
writeLines(c(sprintf("gstat %s, sp %s, %s", packageVersion("gstat"), packageVersion("sp"),
                     R.version.string)), "VERSIONS")
