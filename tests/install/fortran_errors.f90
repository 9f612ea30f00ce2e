! The documented error statuses through the Fortran module (the install
! test): a call out of order, a buffer of the wrong size, a NaN input and
! a mesh naming an unknown node each give their FSI_ERROR_* status and a
! message; a good call then works.
program fortran_errors
  use, intrinsic :: iso_c_binding, only: c_double, c_int64_t
  use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan
  use sphfsi
  implicit none
  type(fsi_participant) :: p
  character(len=512) :: case_file
  real(c_double) :: coords(2, 4) = reshape([0.15d0, 0.06d0, 0.25d0, 0.06d0, &
                                            0.25d0, 0.12d0, 0.15d0, 0.12d0], [2, 4])
  integer(c_int64_t) :: facets(2, 4) = reshape([1, 2, 2, 3, 3, 4, 4, 1], [2, 4])
  integer(c_int64_t) :: unknown(2, 4) = reshape([1, 2, 2, 3, 3, 9, 9, 1], [2, 4])
  integer(c_int64_t) :: ids(4) = [1, 2, 3, 4]
  real(c_double) :: f(2, 4), wrong(2, 3), u(2, 4)
  integer :: status, failures
  failures = 0
  call get_command_argument(1, case_file)
  call fsi_create(trim(case_file), p, status)
  call expect(status, FSI_OK, 'create', '')
  call fsi_read_forces(p, f, status)
  call expect(status, FSI_ERROR_ORDER, 'read before initialize', 'call setInterfaceMesh() first')
  call fsi_set_interface_mesh(p, coords, unknown, status, ids)
  call expect(status, FSI_ERROR_INPUT, 'unknown node', 'names node id 9')
  call fsi_set_interface_mesh(p, coords, facets, status, ids)
  call expect(status, FSI_OK, 'mesh', '')
  call fsi_initialize(p, status)
  call expect(status, FSI_OK, 'initialize', '')
  call fsi_write_displacements(p, wrong, status)
  call expect(status, FSI_ERROR_SIZE, 'wrong size', 'must hold 8')
  u = 0.0d0
  u(2, 3) = ieee_value(u(2, 3), ieee_quiet_nan)
  call fsi_write_displacements(p, u, status)
  call expect(status, FSI_ERROR_VALUE, 'NaN', 'node 2 component y is nan')
  call fsi_read_forces(p, f, status)
  call expect(status, FSI_OK, 'read', '')
  call fsi_finalize(p, status)
  call fsi_destroy(p)
  if (failures > 0) error stop 1
  print '(a)', 'fortran_errors: every status as documented'
contains
  subroutine expect(status, want, what, text)
    integer, intent(in) :: status, want
    character(len=*), intent(in) :: what, text
    character(len=:), allocatable :: msg
    msg = fsi_last_error()
    if (status /= want .or. index(msg, text) == 0) then
      print '(a,a,a,i0,a,i0,a,a)', 'FAIL ', what, ': status ', status, ' (want ', want, '): ', msg
      failures = failures + 1
    else if (want /= FSI_OK) then
      print '(a,a,a,i0,a,a)', 'ok   ', what, ': status ', status, ': ', msg
    end if
  end subroutine
end program
