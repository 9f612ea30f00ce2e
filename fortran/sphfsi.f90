! sphfsi.f90: the Fortran interface of the sphfsi coupler, over its C API
! (fsi/fsi.h) through ISO_C_BINDING. Compile it with your program and link
! libsphfsi_fsi (CMake: ${sphfsi_FORTRAN_MODULE_SOURCE} and sphfsi::fsi).
!
!   use sphfsi
!   type(fsi_participant) :: p
!   integer :: status
!   call fsi_create("fluid.toml", p, status)
!   if (status /= FSI_OK) print *, fsi_last_error()
!   call fsi_set_interface_mesh(p, coords, facets, status, ids)
!   call fsi_initialize(p, status)
!   do while (fsi_is_coupling_ongoing(p))
!     call fsi_read_forces(p, f, status)
!     ... step the structure ...
!     call fsi_write_displacements(p, u, status)
!     call fsi_write_velocities(p, v, status)
!     call fsi_advance(p, dt, status)
!   end do
!   call fsi_finalize(p, status)
!   call fsi_destroy(p)
!
! Arrays are dim x n_nodes (coords(d, k): component d of node k) and
! dim x n_facets for facets. Facets name nodes by their ids(k) when ids is
! present (give ids = [(k, k = 1, n)] for Fortran's 1-based numbering),
! else by 0-based index. Each subroutine sets status to FSI_OK (0) or one of
! the error codes below; fsi_last_error() gives the message.
module sphfsi
  use, intrinsic :: iso_c_binding
  implicit none
  private

  integer, parameter, public :: FSI_OK = 0, FSI_ERROR_INPUT = 1, FSI_ERROR_ORDER = 2, &
                                FSI_ERROR_SIZE = 3, FSI_ERROR_VALUE = 4, FSI_ERROR_RUN = 5, &
                                FSI_ERROR_ARGUMENT = 6
  integer, parameter, public :: FSI_EXPLICIT = 0, FSI_AITKEN = 1, FSI_IQN_ILS = 2

  type, public :: fsi_participant
    type(c_ptr) :: handle = c_null_ptr
  end type

  public :: fsi_create, fsi_destroy, fsi_last_error, fsi_dimension, fsi_set_interface_mesh, &
            fsi_initialize, fsi_interface_particles, fsi_write_displacements, &
            fsi_write_velocities, fsi_advance, fsi_read_forces, fsi_max_time_step_size, &
            fsi_fluid_time_step_size, fsi_is_coupling_ongoing, fsi_time, &
            fsi_requires_writing_checkpoint, fsi_requires_reading_checkpoint, fsi_iterations, &
            fsi_write_checkpoint, fsi_read_checkpoint, fsi_finalize

  interface
    function c_last_error() bind(c, name="fsi_last_error") result(s)
      import :: c_ptr
      type(c_ptr) :: s
    end function
    function c_create(case_file, name, layers, coupling, tolerance, max_iterations, output, out) &
        bind(c, name="fsi_create_with_options") result(r)
      import :: c_char, c_int, c_double, c_ptr
      character(kind=c_char), intent(in) :: case_file(*), name(*)
      integer(c_int), value :: layers, coupling, max_iterations
      real(c_double), value :: tolerance
      type(c_ptr), value :: output
      type(c_ptr), intent(out) :: out
      integer(c_int) :: r
    end function
    subroutine c_destroy(p) bind(c, name="fsi_destroy")
      import :: c_ptr
      type(c_ptr), value :: p
    end subroutine
    function c_dimension(p, dim) bind(c, name="fsi_dimension") result(r)
      import :: c_ptr, c_int
      type(c_ptr), value :: p
      integer(c_int), intent(out) :: dim
      integer(c_int) :: r
    end function
    function c_set_interface_mesh(p, coords, n_nodes, facets, n_facets, ids) &
        bind(c, name="fsi_set_interface_mesh") result(r)
      import :: c_ptr, c_int, c_double, c_size_t, c_int64_t
      type(c_ptr), value :: p
      real(c_double), intent(in) :: coords(*)
      integer(c_size_t), value :: n_nodes, n_facets
      integer(c_int64_t), intent(in) :: facets(*)
      type(c_ptr), value :: ids
      integer(c_int) :: r
    end function
    function c_advance(p, dt) bind(c, name="fsi_advance") result(r)
      import :: c_ptr, c_int, c_double
      type(c_ptr), value :: p
      real(c_double), value :: dt
      integer(c_int) :: r
    end function
    function c_get_size(p, n) bind(c, name="fsi_interface_particles") result(r)
      import :: c_ptr, c_int, c_size_t
      type(c_ptr), value :: p
      integer(c_size_t), intent(out) :: n
      integer(c_int) :: r
    end function
    function c_iterations(p, n) bind(c, name="fsi_iterations") result(r)
      import :: c_ptr, c_int
      type(c_ptr), value :: p
      integer(c_int), intent(out) :: n
      integer(c_int) :: r
    end function
  end interface

  abstract interface
    function c_simple(p) bind(c) result(r)
      import :: c_ptr, c_int
      type(c_ptr), value :: p
      integer(c_int) :: r
    end function
    function c_write(p, x, n) bind(c) result(r)
      import :: c_ptr, c_int, c_double, c_size_t
      type(c_ptr), value :: p
      real(c_double), intent(in) :: x(*)
      integer(c_size_t), value :: n
      integer(c_int) :: r
    end function
    function c_read(p, x, n) bind(c) result(r)
      import :: c_ptr, c_int, c_double, c_size_t
      type(c_ptr), value :: p
      real(c_double), intent(out) :: x(*)
      integer(c_size_t), value :: n
      integer(c_int) :: r
    end function
    function c_path(p, path) bind(c) result(r)
      import :: c_ptr, c_int, c_char
      type(c_ptr), value :: p
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int) :: r
    end function
    function c_get_double(p, x) bind(c) result(r)
      import :: c_ptr, c_int, c_double
      type(c_ptr), value :: p
      real(c_double), intent(out) :: x
      integer(c_int) :: r
    end function
  end interface

  ! The C functions of those shapes, bound by name.
  procedure(c_simple), bind(c, name="fsi_initialize") :: c_initialize
  procedure(c_simple), bind(c, name="fsi_finalize") :: c_finalize
  procedure(c_path), bind(c, name="fsi_write_checkpoint") :: c_write_checkpoint
  procedure(c_path), bind(c, name="fsi_read_checkpoint") :: c_read_checkpoint
  procedure(c_simple), bind(c, name="fsi_is_coupling_ongoing") :: c_is_coupling_ongoing
  procedure(c_simple), bind(c, name="fsi_requires_writing_checkpoint") :: c_requires_writing
  procedure(c_simple), bind(c, name="fsi_requires_reading_checkpoint") :: c_requires_reading
  procedure(c_write), bind(c, name="fsi_write_displacements") :: c_write_displacements
  procedure(c_write), bind(c, name="fsi_write_velocities") :: c_write_velocities
  procedure(c_read), bind(c, name="fsi_read_forces") :: c_read_forces
  procedure(c_get_double), bind(c, name="fsi_max_time_step_size") :: c_max_time_step_size
  procedure(c_get_double), bind(c, name="fsi_fluid_time_step_size") :: c_fluid_time_step_size
  procedure(c_get_double), bind(c, name="fsi_time") :: c_time

contains

  ! A Fortran string as a NUL-terminated C string.
  pure function c_string(s) result(c)
    character(len=*), intent(in) :: s
    character(kind=c_char) :: c(len_trim(s) + 1)
    integer :: i
    do i = 1, len_trim(s)
      c(i) = s(i:i)
    end do
    c(len_trim(s) + 1) = c_null_char
  end function

  !> The message of the last error ("" if none).
  function fsi_last_error() result(msg)
    character(len=:), allocatable :: msg
    character(kind=c_char), pointer :: chars(:)
    type(c_ptr) :: s
    integer :: n
    interface
      function c_strlen(str) bind(c, name="strlen") result(len)
        import :: c_ptr, c_size_t
        type(c_ptr), value :: str
        integer(c_size_t) :: len
      end function
    end interface
    s = c_last_error()
    n = int(c_strlen(s))
    call c_f_pointer(s, chars, [n])
    allocate (character(len=n) :: msg)
    msg = transfer(chars(1:n), msg)
  end function

  !> Creates a participant for the fluid of a case file. Optional: the
  !> interface's name, particle layers, coupling (FSI_EXPLICIT, FSI_AITKEN,
  !> FSI_IQN_ILS), tolerance, iteration cap, and an output folder for frames.
  subroutine fsi_create(case_file, p, status, name, layers, coupling, tolerance, &
                        max_iterations, output)
    character(len=*), intent(in) :: case_file
    type(fsi_participant), intent(out) :: p
    integer, intent(out) :: status
    character(len=*), intent(in), optional :: name, output
    integer, intent(in), optional :: layers, coupling, max_iterations
    real(c_double), intent(in), optional :: tolerance
    character(kind=c_char), allocatable, target :: out_c(:)
    type(c_ptr) :: out_ptr
    integer(c_int) :: l, c, m
    real(c_double) :: tol
    character(len=:), allocatable :: nm
    l = 3; c = FSI_EXPLICIT; m = 20; tol = 1.0d-4; nm = "external"
    if (present(layers)) l = layers
    if (present(coupling)) c = coupling
    if (present(max_iterations)) m = max_iterations
    if (present(tolerance)) tol = tolerance
    if (present(name)) nm = name
    out_ptr = c_null_ptr
    if (present(output)) then
      out_c = c_string(output)
      out_ptr = c_loc(out_c)
    end if
    status = c_create(c_string(case_file), c_string(nm), l, c, tol, m, out_ptr, p%handle)
  end subroutine

  subroutine fsi_destroy(p)
    type(fsi_participant), intent(inout) :: p
    call c_destroy(p%handle)
    p%handle = c_null_ptr
  end subroutine

  subroutine fsi_dimension(p, dim, status)
    type(fsi_participant), intent(in) :: p
    integer, intent(out) :: dim, status
    integer(c_int) :: d
    status = c_dimension(p%handle, d)
    dim = d
  end subroutine

  !> coords(dim, n_nodes), facets(dim, n_facets); ids(n_nodes) optional.
  subroutine fsi_set_interface_mesh(p, coords, facets, status, ids)
    type(fsi_participant), intent(inout) :: p
    real(c_double), intent(in) :: coords(:, :)
    integer(c_int64_t), intent(in) :: facets(:, :)
    integer, intent(out) :: status
    integer(c_int64_t), intent(in), optional, target :: ids(:)
    type(c_ptr) :: ids_ptr
    integer :: dim
    call fsi_dimension(p, dim, status)
    if (status /= FSI_OK) return
    ids_ptr = c_null_ptr
    if (present(ids)) then
      if (size(ids) /= size(coords, 2)) then
        status = FSI_ERROR_SIZE
        return
      end if
      ids_ptr = c_loc(ids)
    end if
    if (size(coords, 1) /= dim .or. size(facets, 1) /= dim) then
      status = FSI_ERROR_SIZE
      return
    end if
    status = c_set_interface_mesh(p%handle, coords, int(size(coords, 2), c_size_t), facets, &
                                  int(size(facets, 2), c_size_t), ids_ptr)
  end subroutine

  subroutine fsi_initialize(p, status)
    type(fsi_participant), intent(inout) :: p
    integer, intent(out) :: status
    status = c_initialize(p%handle)
  end subroutine

  subroutine fsi_interface_particles(p, n, status)
    type(fsi_participant), intent(in) :: p
    integer, intent(out) :: n, status
    integer(c_size_t) :: m
    status = c_get_size(p%handle, m)
    n = int(m)
  end subroutine

  !> u(dim, n_nodes): the nodes' displacements at the end of the next advance.
  subroutine fsi_write_displacements(p, u, status)
    type(fsi_participant), intent(inout) :: p
    real(c_double), intent(in) :: u(:, :)
    integer, intent(out) :: status
    status = c_write_displacements(p%handle, u, int(size(u), c_size_t))
  end subroutine

  subroutine fsi_write_velocities(p, v, status)
    type(fsi_participant), intent(inout) :: p
    real(c_double), intent(in) :: v(:, :)
    integer, intent(out) :: status
    status = c_write_velocities(p%handle, v, int(size(v), c_size_t))
  end subroutine

  subroutine fsi_advance(p, dt, status)
    type(fsi_participant), intent(inout) :: p
    real(c_double), intent(in) :: dt
    integer, intent(out) :: status
    status = c_advance(p%handle, dt)
  end subroutine

  !> f(dim, n_nodes): the fluid's forces on the nodes [N; N/m in 2D].
  subroutine fsi_read_forces(p, f, status)
    type(fsi_participant), intent(in) :: p
    real(c_double), intent(out) :: f(:, :)
    integer, intent(out) :: status
    status = c_read_forces(p%handle, f, int(size(f), c_size_t))
  end subroutine

  subroutine fsi_max_time_step_size(p, dt, status)
    type(fsi_participant), intent(in) :: p
    real(c_double), intent(out) :: dt
    integer, intent(out) :: status
    status = c_max_time_step_size(p%handle, dt)
  end subroutine

  subroutine fsi_fluid_time_step_size(p, dt, status)
    type(fsi_participant), intent(in) :: p
    real(c_double), intent(out) :: dt
    integer, intent(out) :: status
    status = c_fluid_time_step_size(p%handle, dt)
  end subroutine

  logical function fsi_is_coupling_ongoing(p)
    type(fsi_participant), intent(in) :: p
    fsi_is_coupling_ongoing = c_is_coupling_ongoing(p%handle) /= 0
  end function

  subroutine fsi_time(p, t, status)
    type(fsi_participant), intent(in) :: p
    real(c_double), intent(out) :: t
    integer, intent(out) :: status
    status = c_time(p%handle, t)
  end subroutine

  logical function fsi_requires_writing_checkpoint(p)
    type(fsi_participant), intent(inout) :: p
    fsi_requires_writing_checkpoint = c_requires_writing(p%handle) /= 0
  end function

  logical function fsi_requires_reading_checkpoint(p)
    type(fsi_participant), intent(inout) :: p
    fsi_requires_reading_checkpoint = c_requires_reading(p%handle) /= 0
  end function

  subroutine fsi_iterations(p, n, status)
    type(fsi_participant), intent(in) :: p
    integer, intent(out) :: n, status
    integer(c_int) :: m
    status = c_iterations(p%handle, m)
    n = m
  end subroutine

  ! Restart: between time windows, the fluid's whole state to an HDF5 file
  ! (fsi::Participant::writeCheckpoint); read into a new participant of the
  ! same case and mesh after fsi_initialize.
  subroutine fsi_write_checkpoint(p, path, status)
    type(fsi_participant), intent(in) :: p
    character(len=*), intent(in) :: path
    integer, intent(out) :: status
    status = c_write_checkpoint(p%handle, c_string(path))
  end subroutine

  subroutine fsi_read_checkpoint(p, path, status)
    type(fsi_participant), intent(inout) :: p
    character(len=*), intent(in) :: path
    integer, intent(out) :: status
    status = c_read_checkpoint(p%handle, c_string(path))
  end subroutine

  subroutine fsi_finalize(p, status)
    type(fsi_participant), intent(inout) :: p
    integer, intent(out) :: status
    status = c_finalize(p%handle)
  end subroutine

end module sphfsi
