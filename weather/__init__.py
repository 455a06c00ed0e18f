"""Weather: GRIB/NetCDF forecasts decoded into a validated 4-D wind and temperature field."""
