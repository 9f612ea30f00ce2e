# The C example built with pkg-config instead of CMake:
#   PKG_CONFIG_PATH=PREFIX/lib/pkgconfig make
CFLAGS += -O2 -Wall $(shell pkg-config --cflags sphfsi)
LDLIBS += $(shell pkg-config --libs sphfsi) -lm

spring_plate_c_pc: spring_plate_c.c
	$(CC) $(CFLAGS) -o $@ $< $(LDLIBS)

clean:
	rm -f spring_plate_c_pc
