# Fuzz targets: being written (fuzz/README.md).
